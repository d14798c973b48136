//! `neusoga view` end to end in a real browser: Debian's chromium, headless (WebGL 2 on
//! SwiftShader), driven over the Chrome DevTools Protocol. The page of a run shows the shape
//! (pixel probes inside and outside), a vertex dragged with the mouse and saved changes
//! model.json by exactly that vertex (the previous file kept as model.json.bak), the shader's G
//! matches the Rust evaluation at probe points, and a save of an invalid model shows its error
//! and leaves the file untouched. The server's own refusals (unknown paths, oversized and
//! invalid requests) are checked over plain HTTP, without a browser. Without chromium the
//! browser test says so and passes, unless `NEUSOGA_REQUIRE_BROWSER=1` (CI).

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use nalgebra::Point2;
use neusoga_pipeline::areaspline::{Field, Model};
use serde_json::{json, Value};

/// A 160² ring with a bar across its top, as a PNG.
fn mask_png(path: &Path) {
    let img = image::GrayImage::from_fn(160, 160, |c, r| {
        let d2 = (r as f64 - 80.0).powi(2) + (c as f64 - 80.0).powi(2);
        let ring = (400.0..3600.0).contains(&d2);
        let bar = (30..50).contains(&r) && (20..140).contains(&c);
        image::Luma([if ring || bar { 255 } else { 0 }])
    });
    img.save(path).unwrap();
}

/// A `neusoga run` folder of the mask.
fn run_folder(dir: &Path) -> PathBuf {
    let png = dir.join("mask.png");
    mask_png(&png);
    let out = dir.join("run");
    let o = Command::new(env!("CARGO_BIN_EXE_neusoga"))
        .args(["run", png.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

/// A child process killed when dropped.
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// `neusoga view PATH --port 0`, and the address it serves.
fn serve(path: &Path) -> (Killed, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_neusoga"))
        .args(["view", path.to_str().unwrap(), "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let start = line.find("http://127.0.0.1:").expect(&line) + 7;
    let addr = line[start..].split('/').next().unwrap().to_string();
    (Killed(child), addr)
}

/// One HTTP/1.1 request; `(status, body)`, the body read to its `Content-Length` (a server
/// may keep the connection open) or to the end.
fn http(addr: &str, request: &str, body: &[u8]) -> (u16, String) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    s.write_all(request.as_bytes()).unwrap();
    let _ = s.write_all(body);
    let mut reader = BufReader::new(s);
    let mut status_line = String::new();
    let _ = reader.read_line(&mut status_line);
    let status = status_line
        .split(' ')
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    let mut length = None;
    loop {
        let mut line = String::new();
        if reader.read_line(&mut line).unwrap_or(0) == 0 || line == "\r\n" {
            break;
        }
        if let Some((k, v)) = line.split_once(':') {
            if k.eq_ignore_ascii_case("content-length") {
                length = v.trim().parse::<usize>().ok();
            }
        }
    }
    let mut out = Vec::new();
    match length {
        Some(n) => {
            out.resize(n, 0);
            let _ = reader.read_exact(&mut out);
        }
        None => {
            let _ = reader.read_to_end(&mut out);
        }
    }
    (status, String::from_utf8_lossy(&out).into_owned())
}

fn get(addr: &str, path: &str) -> (u16, String) {
    http(
        addr,
        &format!("GET {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"),
        b"",
    )
}

fn post(addr: &str, path: &str, body: &[u8]) -> (u16, String) {
    let head = format!(
        "POST {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\nContent-Length: {}\r\n\r\n",
        body.len()
    );
    http(addr, &head, body)
}

#[test]
fn the_server_refuses_what_it_must() {
    let dir = tempfile::tempdir().unwrap();
    let run = run_folder(dir.path());
    let model = std::fs::read(run.join("model.json")).unwrap();
    let (_server, addr) = serve(&run);
    assert!(addr.starts_with("127.0.0.1:"), "{addr}: loopback only");
    assert_eq!(get(&addr, "/api/model").0, 200);
    assert_eq!(get(&addr, "/api/observation.png").0, 200);
    for path in [
        "/../report.json",
        "/api/model/../../etc/passwd",
        "/edt.npy",
        "/report.json",
    ] {
        assert_eq!(get(&addr, path).0, 404, "{path}");
    }
    assert_eq!(get(&addr, "/api/save").0, 405);
    assert_eq!(get(&addr, "/api/shader?degree=3&radius=-1").0, 400);
    let (status, body) = post(&addr, "/api/save", br#"{"format": "neusoga/1"}"#);
    assert_eq!(status, 400, "{body}");
    assert!(body.contains("not saved"), "{body}");
    let huge = format!(
        "POST /api/save HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\nContent-Length: {}\r\n\r\n",
        1u64 << 40
    );
    assert_eq!(http(&addr, &huge, b"{").0, 413);
    assert_eq!(
        std::fs::read(run.join("model.json")).unwrap(),
        model,
        "file untouched"
    );
    assert!(!run.join("model.json.bak").exists());
}

/// The browser: `$NEUSOGA_CHROMIUM`, else `chromium`, `chromium-browser`, `google-chrome`.
fn chromium() -> Option<PathBuf> {
    let named = std::env::var_os("NEUSOGA_CHROMIUM").map(PathBuf::from);
    let names = ["chromium", "chromium-browser", "google-chrome"].map(PathBuf::from);
    let found = named.into_iter().chain(names).find(|c| {
        Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    });
    if found.is_none() {
        if std::env::var_os("NEUSOGA_REQUIRE_BROWSER").is_some_and(|v| v == "1") {
            panic!("NEUSOGA_REQUIRE_BROWSER=1 but no chromium (scripts/install-chromium.sh)");
        }
        eprintln!(
            "skipped: no chromium (set $NEUSOGA_CHROMIUM or run scripts/install-chromium.sh)"
        );
    }
    found
}

/// A page of headless chromium, driven over the DevTools protocol.
struct Page {
    ws: tungstenite::WebSocket<TcpStream>,
    next: u64,
    _browser: Killed,
}

impl Page {
    fn open(browser: &Path, url: &str, profile: &Path) -> Page {
        let child = Command::new(browser)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-dev-shm-usage",
                "--enable-unsafe-swiftshader",
                "--use-angle=swiftshader",
                "--remote-debugging-port=0",
                "--window-size=1300,820",
            ])
            .arg(format!("--user-data-dir={}", profile.display()))
            .arg(url)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let browser = Killed(child);
        let port_file = profile.join("DevToolsActivePort");
        let t0 = Instant::now();
        let port = loop {
            if let Some(p) = std::fs::read_to_string(&port_file)
                .ok()
                .and_then(|t| t.lines().next().map(str::to_string))
            {
                break p;
            }
            assert!(
                t0.elapsed() < Duration::from_secs(60),
                "chromium did not start"
            );
            std::thread::sleep(Duration::from_millis(100));
        };
        let addr = format!("127.0.0.1:{port}");
        let ws_url = loop {
            let (_, list) = get(&addr, "/json/list");
            let pages: Value = serde_json::from_str(&list).unwrap_or(Value::Null);
            let page = pages
                .as_array()
                .into_iter()
                .flatten()
                .find(|p| p["type"] == "page");
            if let Some(u) = page.and_then(|p| p["webSocketDebuggerUrl"].as_str()) {
                break u.to_string();
            }
            assert!(
                t0.elapsed() < Duration::from_secs(60),
                "no page target: {list}"
            );
            std::thread::sleep(Duration::from_millis(100));
        };
        let stream = TcpStream::connect(&addr).unwrap();
        let (ws, _) = tungstenite::client(ws_url.as_str(), stream).unwrap();
        Page {
            ws,
            next: 1,
            _browser: browser,
        }
    }

    /// One protocol call: its result, or the protocol's error.
    fn try_call(&mut self, method: &str, params: Value) -> Result<Value, Value> {
        let id = self.next;
        self.next += 1;
        let msg = json!({ "id": id, "method": method, "params": params }).to_string();
        self.ws.send(tungstenite::Message::text(msg)).unwrap();
        loop {
            let m = self.ws.read().unwrap();
            let Ok(text) = m.to_text() else { continue };
            let v: Value = serde_json::from_str(text).unwrap_or(Value::Null);
            if v["id"] == id {
                return match v.get("error") {
                    Some(e) => Err(e.clone()),
                    None => Ok(v["result"].clone()),
                };
            }
        }
    }

    /// One protocol call, its result.
    fn call(&mut self, method: &str, params: Value) -> Value {
        self.try_call(method, params)
            .unwrap_or_else(|e| panic!("{method}: {e}"))
    }

    /// Waits until the page has loaded and started (its context may be replaced meanwhile).
    fn wait_ready(&mut self) {
        let ready = "new Promise((done) => { const poll = () => window.neusoga ? done(window.neusoga.ready.then(() => 'ready')) : setTimeout(poll, 50); poll(); })";
        let params = json!({ "expression": ready, "awaitPromise": true, "returnByValue": true });
        let t0 = Instant::now();
        loop {
            if let Ok(r) = self.try_call("Runtime.evaluate", params.clone()) {
                if r["result"]["value"] == "ready" {
                    return;
                }
                assert!(r.get("exceptionDetails").is_none(), "the page failed: {r}");
            }
            assert!(
                t0.elapsed() < Duration::from_secs(120),
                "the page did not start"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// A JS expression's value (promises awaited).
    fn eval(&mut self, expr: &str) -> Value {
        let params = json!({ "expression": expr, "awaitPromise": true, "returnByValue": true });
        let r = self.call("Runtime.evaluate", params);
        assert!(r.get("exceptionDetails").is_none(), "{expr}: {r}");
        r["result"]["value"].clone()
    }

    fn mouse(&mut self, kind: &str, x: f64, y: f64, buttons: u32) {
        let params = json!({ "type": kind, "x": x, "y": y, "button": "left", "buttons": buttons, "clickCount": 1 });
        self.call("Input.dispatchMouseEvent", params);
    }

    fn click(&mut self, x: f64, y: f64) {
        self.mouse("mousePressed", x, y, 1);
        self.mouse("mouseReleased", x, y, 0);
    }

    fn click_element(&mut self, id: &str) {
        let r = self.eval(&format!(
            "(() => {{ const b = document.getElementById('{id}').getBoundingClientRect(); return [b.left + b.width / 2, b.top + b.height / 2]; }})()"
        ));
        self.click(r[0].as_f64().unwrap(), r[1].as_f64().unwrap());
    }
}

fn vertices(m: &Model) -> Vec<(usize, usize, usize, Point2<f64>)> {
    let mut v = Vec::new();
    for (p, part) in m.parts.iter().enumerate() {
        for (r, ring) in part.rings.iter().enumerate() {
            v.extend(ring.iter().enumerate().map(|(i, &q)| (p, r, i, q)));
        }
    }
    v
}

#[test]
fn drag_save_and_the_shader_in_chromium() {
    let Some(browser) = chromium() else { return };
    let dir = tempfile::tempdir().unwrap();
    let run = run_folder(dir.path());
    let before_text = std::fs::read_to_string(run.join("model.json")).unwrap();
    let before = Model::from_json(&before_text).unwrap();
    let (_server, addr) = serve(&run);
    let mut page = Page::open(
        &browser,
        &format!("http://{addr}/"),
        &dir.path().join("profile"),
    );
    page.wait_ready();
    let ms = page.eval("window.neusoga.frameMs(1)").as_f64().unwrap();
    eprintln!("one redraw after an edit: {ms:.1} ms (this browser's WebGL)");

    // the canvas shows the shape: opaque-ish inside (G ≈ 1), faint outside (G ≈ 0)
    let inside = page.eval("window.neusoga.pixelAt(80.5, 115.5)");
    let outside = page.eval("window.neusoga.pixelAt(5.5, 150.5)");
    let alpha = |v: &Value| v[3].as_u64().unwrap();
    assert!(
        alpha(&inside) > 120 && alpha(&outside) < 60,
        "{inside} {outside}"
    );

    // drag vertex 5 of the outer ring by (+12, −9) screen px, then save with the button
    let (p, r, i) = (0, 0, 5);
    let v = page.eval(&format!("window.neusoga.vertexClient({p}, {r}, {i})"));
    let (x, y) = (v["x"].as_f64().unwrap(), v["y"].as_f64().unwrap());
    let scale = page.eval("window.neusoga.state.scale").as_f64().unwrap();
    page.mouse("mousePressed", x, y, 1);
    page.mouse("mouseMoved", x + 6.0, y - 4.5, 1);
    page.mouse("mouseMoved", x + 12.0, y - 9.0, 1);
    page.mouse("mouseReleased", x + 12.0, y - 9.0, 0);
    page.click_element("save");
    let saved =
        page.eval("window.neusoga.lastSave.then(r => r.saved ? 'saved' : JSON.stringify(r))");
    assert_eq!(saved, "saved");

    let after =
        Model::from_json(&std::fs::read_to_string(run.join("model.json")).unwrap()).unwrap();
    assert_eq!(
        std::fs::read_to_string(run.join("model.json.bak")).unwrap(),
        before_text
    );
    let (va, vb) = (vertices(&before), vertices(&after));
    assert_eq!(va.len(), vb.len());
    let moved: Vec<_> = va.iter().zip(&vb).filter(|(a, b)| a.3 != b.3).collect();
    assert_eq!(moved.len(), 1, "exactly one vertex changed: {moved:?}");
    let (a, b) = moved[0];
    assert_eq!((a.0, a.1, a.2), (p, r, i));
    let d = b.3 - a.3;
    assert!(
        // the browser carries pointer positions in f32: 1e-3 px is far below a screen pixel
        (d.x - 12.0 / scale).abs() < 1e-3 && (d.y + 9.0 / scale).abs() < 1e-3,
        "{d:?}"
    );
    assert_eq!(after.kernel, before.kernel);

    // the shader's G at probe points equals the Rust evaluation of the saved model
    let pts: Vec<[f64; 2]> = (0..400)
        .map(|k| {
            [
                2.0 + 156.0 * (k % 20) as f64 / 19.0,
                2.0 + 156.0 * (k / 20) as f64 / 19.0,
            ]
        })
        .collect();
    let got = page.eval(&format!("window.neusoga.fieldAt({})", json!(pts)));
    let field = after.field().unwrap();
    let worst = pts
        .iter()
        .zip(got.as_array().unwrap())
        .map(|(q, g)| (g[0].as_f64().unwrap() - field.value(Point2::new(q[0], q[1]))).abs())
        .fold(0.0f64, f64::max);
    assert!(worst <= 1e-4, "shader against Rust: {worst:e}");

    // an invalid model is refused in the page, the file untouched
    let saved_text = std::fs::read_to_string(run.join("model.json")).unwrap();
    page.eval("window.neusoga.state.model.kernel.radius = -1; 0");
    page.click_element("save");
    page.eval("window.neusoga.lastSave.then(() => 0)");
    let status = page.eval("[document.getElementById('status').className, document.getElementById('status').textContent]");
    assert_eq!(status[0], "error", "{status}");
    assert!(
        status[1].as_str().unwrap().contains("not saved"),
        "{status}"
    );
    assert_eq!(
        std::fs::read_to_string(run.join("model.json")).unwrap(),
        saved_text
    );

    // a screenshot (for docs/editor.png: NEUSOGA_SCREENSHOT=docs/editor.png)
    page.eval("window.neusoga.state.model.kernel.radius = window.neusoga.state.model.kernel.h * (window.neusoga.state.model.kernel.degree + 1) / 2; const s = document.getElementById('status'); s.textContent = 'saved'; s.className = ''; 0");
    let shot = page.call("Page.captureScreenshot", json!({ "format": "png" }));
    let png = base64::Engine::decode(
        &base64::engine::general_purpose::STANDARD,
        shot["data"].as_str().unwrap(),
    )
    .unwrap();
    assert!(image::load_from_memory(&png).is_ok());
    if let Some(path) = std::env::var_os("NEUSOGA_SCREENSHOT") {
        std::fs::write(path, &png).unwrap();
    }
}
