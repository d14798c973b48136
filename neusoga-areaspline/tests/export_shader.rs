//! The exported shaders: GLSL and WGSL parse and validate (naga), and evaluated in a real
//! browser (Debian's chromium, headless, WebGL 2 on SwiftShader) they agree with the Rust
//! evaluation at 10 000 points to 1e-4 (f32). WGSL runs there as naga's GLSL ES translation of
//! it. Without chromium the browser tests say so and pass, unless `NEUSOGA_REQUIRE_BROWSER=1`
//! (CI, after `scripts/install-chromium.sh`).

mod export_common;

use std::path::PathBuf;
use std::process::Command;

use export_common::{model, points};
use nalgebra::Point2;
use neusoga_areaspline::{export, Field, Kernel, Language, Model, ModelPart};

/// The fragment shader wrapped around an exported GLSL evaluator: each pixel evaluates G and
/// its gradient at the point stored in its texel of `pts`.
fn glsl_fragment(exported: &str) -> String {
    format!(
        "#version 300 es\nprecision highp float;\nprecision highp int;\nprecision highp sampler2D;\nuniform sampler2D pts;\nout vec4 result;\n{exported}\nvoid main() {{\n  vec2 p = texelFetch(pts, ivec2(gl_FragCoord.xy), 0).xy;\n  result = vec4(neusoga_value(p), neusoga_gradient(p), 1.0);\n}}\n"
    )
}

/// The WGSL entry point wrapped around an exported WGSL evaluator, the same computation.
fn wgsl_module(exported: &str) -> String {
    format!(
        "{exported}\n@group(0) @binding(0) var pts: texture_2d<f32>;\n@fragment\nfn main(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {{\n  let p = textureLoad(pts, vec2<i32>(pos.xy), 0).xy;\n  return vec4<f32>(neusoga_value(p), neusoga_gradient(p), 1.0);\n}}\n"
    )
}

fn validate(module: &naga::Module) -> naga::valid::ModuleInfo {
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(module)
    .unwrap_or_else(|e| panic!("invalid module: {e:?}"))
}

/// WGSL → GLSL ES 3.00 (WebGL 2) through naga.
fn wgsl_to_glsl_es(wgsl: &str) -> String {
    let module =
        naga::front::wgsl::parse_str(wgsl).unwrap_or_else(|e| panic!("{}", e.emit_to_string(wgsl)));
    let info = validate(&module);
    let options = naga::back::glsl::Options {
        version: naga::back::glsl::Version::Embedded {
            version: 300,
            is_webgl: true,
        },
        ..Default::default()
    };
    let pipeline = naga::back::glsl::PipelineOptions {
        shader_stage: naga::ShaderStage::Fragment,
        entry_point: "main".into(),
        multiview: None,
    };
    let mut out = String::new();
    let mut w = naga::back::glsl::Writer::new(
        &mut out,
        &module,
        &info,
        &options,
        &pipeline,
        naga::proc::BoundsCheckPolicies::default(),
    )
    .expect("a GLSL writer");
    w.write().expect("GLSL ES of the WGSL");
    out
}

/// A star of `n` vertices: the size of model the editor drags at 30 frames per second.
fn star(n: usize) -> Model {
    let ring = (0..n)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            let r = 30.0 + 8.0 * (9.0 * t).cos();
            Point2::new(45.0 + r * t.cos(), 40.0 + r * t.sin())
        })
        .collect();
    Model::new(
        Kernel::from_radius(3, 2.0).unwrap(),
        vec![ModelPart {
            id: 0,
            rings: vec![ring],
        }],
    )
}

#[test]
fn wgsl_parses_and_validates_for_every_degree() {
    for d in 0..=5 {
        let src = wgsl_module(&export(&model(d), Language::Wgsl).unwrap());
        let module = naga::front::wgsl::parse_str(&src)
            .unwrap_or_else(|e| panic!("degree {d}: {}", e.emit_to_string(&src)));
        validate(&module);
        assert!(wgsl_to_glsl_es(&src).contains("void main()"));
    }
}

#[test]
fn shaders_of_an_empty_model_are_valid() {
    let empty = Model::new(Kernel::from_radius(1, 1.0).unwrap(), Vec::new());
    let src = wgsl_module(&export(&empty, Language::Wgsl).unwrap());
    validate(&naga::front::wgsl::parse_str(&src).unwrap());
    let glsl = export(&empty, Language::Glsl).unwrap();
    assert!(glsl.contains("NEUSOGA_EDGE_COUNT = 1;"), "{glsl}");
}

/// The browser: `$NEUSOGA_CHROMIUM`, else `chromium` (Debian), `chromium-browser`,
/// `google-chrome` on the PATH.
fn chromium() -> Option<PathBuf> {
    let named = std::env::var_os("NEUSOGA_CHROMIUM").map(PathBuf::from);
    let found = named.into_iter().chain(
        ["chromium", "chromium-browser", "google-chrome"]
            .iter()
            .map(PathBuf::from),
    );
    for c in found {
        let ok = Command::new(&c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success());
        if ok {
            return Some(c);
        }
    }
    if std::env::var_os("NEUSOGA_REQUIRE_BROWSER").is_some_and(|v| v == "1") {
        panic!("NEUSOGA_REQUIRE_BROWSER=1 but no chromium found (scripts/install-chromium.sh)");
    }
    eprintln!("skipped: no chromium (set $NEUSOGA_CHROMIUM or run scripts/install-chromium.sh)");
    None
}

/// A page that draws `fragment` over a `side` × `side` RGBA32F target whose pixels read their
/// points from a float texture (unit 0), and prints the pixels (or the compile log) into
/// `#out`; `edges`, when given, go into `neusoga_edge_texture` (unit 1, 64 texels a row).
fn page(fragment: &str, pts: &[(f32, f32)], side: usize, edges: &[[f32; 4]]) -> String {
    let mut data = vec![0.0f32; side * side * 4];
    for (i, &(x, y)) in pts.iter().enumerate() {
        data[4 * i] = x;
        data[4 * i + 1] = y;
    }
    let data: Vec<String> = data.iter().map(|v| format!("{v:?}")).collect();
    let rows = edges.len().div_ceil(64).max(1);
    let mut edge_data = vec![0.0f32; 64 * rows * 4];
    for (i, e) in edges.iter().enumerate() {
        edge_data[4 * i..4 * i + 4].copy_from_slice(e);
    }
    let edge_data: Vec<String> = edge_data.iter().map(|v| format!("{v:?}")).collect();
    let fragment = serde_json::to_string(fragment).unwrap();
    format!(
        r#"<!doctype html><html><body><canvas id="c" width="{side}" height="{side}"></canvas><pre id="out">pending</pre>
<script>
const out = document.getElementById('out');
try {{
  const N = {side};
  const gl = document.getElementById('c').getContext('webgl2');
  if (!gl) throw new Error('no WebGL 2');
  if (!gl.getExtension('EXT_color_buffer_float')) throw new Error('no EXT_color_buffer_float');
  const shader = (type, src) => {{
    const s = gl.createShader(type); gl.shaderSource(s, src); gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error('compile: ' + gl.getShaderInfoLog(s));
    return s;
  }};
  const prog = gl.createProgram();
  gl.attachShader(prog, shader(gl.VERTEX_SHADER, '#version 300 es\nvoid main() {{ vec2 v = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)); gl_Position = vec4(v * 2.0 - 1.0, 0.0, 1.0); }}'));
  gl.attachShader(prog, shader(gl.FRAGMENT_SHADER, {fragment}));
  gl.linkProgram(prog);
  if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) throw new Error('link: ' + gl.getProgramInfoLog(prog));
  const tex = (data, w = N, h = N) => {{
    const t = gl.createTexture(); gl.bindTexture(gl.TEXTURE_2D, t);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, w, h, 0, gl.RGBA, gl.FLOAT, data);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    return t;
  }};
  const target = tex(null);
  const fb = gl.createFramebuffer(); gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, target, 0);
  gl.activeTexture(gl.TEXTURE1);
  tex(new Float32Array([{edge_data}]), 64, {rows});
  gl.activeTexture(gl.TEXTURE0);
  tex(new Float32Array([{data}]));
  gl.useProgram(prog);
  gl.uniform1i(gl.getUniformLocation(prog, 'pts'), 0);
  const et = gl.getUniformLocation(prog, 'neusoga_edge_texture');
  if (et) {{ gl.uniform1i(et, 1); gl.uniform1i(gl.getUniformLocation(prog, 'neusoga_edge_count'), {count}); }}
  gl.viewport(0, 0, N, N);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  const px = new Float32Array(N * N * 4);
  gl.readPixels(0, 0, N, N, gl.RGBA, gl.FLOAT, px);
  out.textContent = 'ok ' + Array.from(px).join(' ');
}} catch (e) {{ out.textContent = 'error ' + e.message; }}
</script></body></html>"#,
        data = data.join(","),
        edge_data = edge_data.join(","),
        count = edges.len()
    )
}

/// `fragment` evaluated at `pts` in headless chromium: `(value, gx, gy)` per point.
fn run_in_browser(
    browser: &PathBuf,
    fragment: &str,
    pts: &[(f32, f32)],
    edges: &[[f32; 4]],
) -> Vec<[f32; 3]> {
    let side = (pts.len() as f64).sqrt().ceil() as usize;
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("probe.html");
    std::fs::write(&html, page(fragment, pts, side, edges)).unwrap();
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-dev-shm-usage",
            "--enable-unsafe-swiftshader",
            "--use-angle=swiftshader",
            "--virtual-time-budget=60000",
        ])
        .arg(format!(
            "--user-data-dir={}",
            dir.path().join("profile").display()
        ))
        .arg("--dump-dom")
        .arg(format!("file://{}", html.display()))
        .output()
        .expect("run chromium");
    let dom = String::from_utf8_lossy(&out.stdout);
    let start = dom.find("<pre id=\"out\">").expect("the page's output") + 14;
    let text = &dom[start..start + dom[start..].find("</pre>").unwrap()];
    let values = text
        .strip_prefix("ok ")
        .unwrap_or_else(|| panic!("the page: {text}"));
    let v: Vec<f32> = values.split(' ').map(|t| t.parse().unwrap()).collect();
    (0..pts.len())
        .map(|i| [v[4 * i], v[4 * i + 1], v[4 * i + 2]])
        .collect()
}

/// The largest differences of value and gradient from the Rust evaluation at the (f32) points.
fn worst(model: &Model, got: &[[f32; 3]], pts: &[(f32, f32)]) -> (f64, f64) {
    let f = model.field().unwrap();
    let (mut dv, mut dg) = (0.0f64, 0.0f64);
    for (g, &(x, y)) in got.iter().zip(pts) {
        let p = Point2::new(f64::from(x), f64::from(y));
        let (v, d) = (f.value(p), f.gradient(p));
        dv = dv.max((f64::from(g[0]) - v).abs());
        dg = dg.max(
            (f64::from(g[1]) - d.x)
                .abs()
                .max((f64::from(g[2]) - d.y).abs()),
        );
    }
    (dv, dg)
}

fn f32_points() -> Vec<(f32, f32)> {
    points()
        .iter()
        .map(|&(x, y)| (x as f32, y as f32))
        .collect()
}

/// `fragment` (with `edges` for the edge-texture variant) evaluated in the browser at the 10 000
/// points agrees with the Rust evaluation of `m` to 1e-4 in value and gradient.
fn assert_agrees(browser: &PathBuf, name: &str, m: &Model, fragment: &str, edges: &[[f32; 4]]) {
    let pts = f32_points();
    let got = run_in_browser(browser, fragment, &pts, edges);
    let (dv, dg) = worst(m, &got, &pts);
    eprintln!("{name}: largest difference value {dv:e}, gradient {dg:e}");
    assert!(
        dv <= 1e-4 && dg <= 1e-4,
        "{name}: value {dv:e}, gradient {dg:e}"
    );
}

#[test]
fn glsl_agrees_with_rust_in_chromium() {
    let Some(browser) = chromium() else { return };
    for (name, m) in [
        ("degree 1", model(1)),
        ("degree 3", model(3)),
        ("star 500", star(500)),
    ] {
        let fragment = glsl_fragment(&export(&m, Language::Glsl).unwrap());
        assert_agrees(&browser, name, &m, &fragment, &[]);
    }
}

#[test]
fn wgsl_agrees_with_rust_in_chromium() {
    let Some(browser) = chromium() else { return };
    for (name, m) in [("degree 2", model(2)), ("degree 5", model(5))] {
        let fragment = wgsl_to_glsl_es(&wgsl_module(&export(&m, Language::Wgsl).unwrap()));
        assert_agrees(&browser, name, &m, &fragment, &[]);
    }
}

/// Every ring's edges, unmerged, as the editor uploads them.
fn ring_edges(m: &Model) -> Vec<[f32; 4]> {
    let rings = m.parts.iter().flat_map(|p| &p.rings);
    rings
        .flat_map(|r| {
            (0..r.len()).map(move |i| {
                let (a, b) = (r[i], r[(i + 1) % r.len()]);
                [a.x as f32, a.y as f32, b.x as f32, b.y as f32]
            })
        })
        .collect()
}

#[test]
fn edge_texture_glsl_agrees_with_rust_in_chromium() {
    let Some(browser) = chromium() else { return };
    for (name, m) in [("degree 3", model(3)), ("star 500", star(500))] {
        let fragment = glsl_fragment(&neusoga_areaspline::glsl_edge_texture(&m.kernel));
        assert_agrees(
            &browser,
            &format!("{name} (edge texture)"),
            &m,
            &fragment,
            &ring_edges(&m),
        );
    }
}
