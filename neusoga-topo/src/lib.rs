//! Topological abstraction of binary masks (stage T of NeuSOGA): connected components, holes,
//! Betti numbers and Euler number, structural cores (centres of maximal inscribed discs), void
//! nodes (deepest points of holes), optionally the medial axis as a pixel set and a graph, and
//! simple deformations ([`MaskDifference`]: whether a nearly equal mask has the same topology,
//! from its differing pixels alone).
//!
//! # Conventions
//!
//! - Masks are `ndarray` boolean rasters indexed `[row, col]`; `true` is foreground.
//! - Pixel `(row r, col c)` is the unit square `[c, c+1] × [r, r+1]` with centre
//!   `(c + 0.5, r + 0.5)`; x grows right, y grows down. Every `center: [x, y]` in this crate is a
//!   pixel centre in these coordinates; every `pixel: [row, col]` is an index.
//! - Distances and radii are in pixels: the EDT (from `neusoga-edt`) gives every foreground pixel
//!   the Euclidean distance between pixel centres to the nearest background pixel.
//! - Foreground connectivity is 8 by default ([`Connectivity::Eight`]); the background always
//!   uses the dual connectivity (4 for 8, 8 for 4), the pair for which `b0 − b1` equals the Euler
//!   number of the pixel set (checked independently by [`euler_number`]).
//! - A hole is a background component that does not touch the image border; its parent is the
//!   foreground component enclosing it. A component lying inside a hole (a ring inside the hole
//!   of a ring) records that hole as [`Component::enclosing_hole`].
//! - A mask without any background pixel has an infinite EDT (SciPy semantics); its cores are
//!   then measured by [`neusoga_edt::object_distance_transform`] (to the outside of the image),
//!   so radii stay finite.
//! - Output order is deterministic: components and holes in raster order of their first pixel;
//!   cores by component, then radius (largest first), then raster order; voids in hole order.
//!
//! # Features
//!
//! `parallel` (default): cores and voids are computed concurrently with rayon and the EDTs use
//! `neusoga-edt`'s parallel passes; the output is identical to the serial build.
//!
//! # Example
//!
//! ```
//! use ndarray::Array2;
//! use neusoga_topo::{analyze, TopologyOptions};
//!
//! // An annulus: one component, one hole.
//! let mut mask = Array2::from_elem((41, 41), false);
//! for ((r, c), v) in mask.indexed_iter_mut() {
//!     let d = ((r as f64 - 20.0).powi(2) + (c as f64 - 20.0).powi(2)).sqrt();
//!     *v = (8.0..=18.0).contains(&d);
//! }
//! let t = analyze(mask.view(), &TopologyOptions::default()).unwrap();
//! assert_eq!((t.betti.b0, t.betti.b1, t.euler), (1, 1, 0));
//! assert_eq!(t.voids.len(), 1);
//! assert_eq!(t.voids[0].pixel, [20, 20]); // the centre of the hole
//! assert!(t.cores.iter().all(|c| c.component == 0));
//! let json = t.to_json().unwrap();
//! assert!(json.contains("\"betti\""));
//! ```

mod cores;
mod label;
mod medial;
mod simple;
mod voids;

use ndarray::ArrayView2;
use serde::{Deserialize, Serialize};

pub use cores::{local_maxima, pixel_center, Core, Peak};
use label::Members;
pub use label::{
    betti_numbers, euler_number, label, Betti, BoundingBox, Component, Hole, Labelling, RunLabels,
};
pub use medial::{medial_axis, MedialAxis, MedialEdge, MedialNode, MedialNodeKind, MedialOptions};
pub use simple::{is_simple, Deformation, MaskDifference};
pub use voids::Void;

/// Foreground connectivity; the background uses the dual one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Connectivity {
    /// Edge neighbours only (background then uses 8-connectivity).
    Four,
    /// Edge and corner neighbours (background then uses 4-connectivity). The default.
    #[default]
    Eight,
}

impl Connectivity {
    /// The connectivity used for the background.
    pub fn dual(self) -> Self {
        match self {
            Connectivity::Four => Connectivity::Eight,
            Connectivity::Eight => Connectivity::Four,
        }
    }
}

/// Options of the topological abstraction, in the style of lyon's `FillOptions`: build with
/// `TopologyOptions::default()` (also [`TopologyOptions::DEFAULT`]) and override fields or use
/// the `with_*` builder methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopologyOptions {
    /// Foreground connectivity. Default: [`Connectivity::Eight`].
    pub connectivity: Connectivity,
    /// Minimum distance in pixels between the centres of two cores of the same component.
    /// Must be finite and `>= 0`. The default is the authors' demo's. Default: 8.0.
    pub min_core_distance: f64,
    /// Relative threshold: maxima with a radius below `core_threshold × (largest radius)` are
    /// dropped, except each component's deepest point. Must lie in `[0, 1]`. Default: 0.05.
    pub core_threshold: f64,
    /// Drop a core whose centre lies inside the disc of a kept core (kept cores are processed
    /// from the largest radius down, so the kept one is never smaller). Default: `true`.
    pub suppress_inside_discs: bool,
    /// Compute the medial axis ([`Topology::medial_axis`]). Default: `false`.
    pub medial_axis: bool,
    /// Medial-axis parameters, used when `medial_axis` is set. Default:
    /// [`MedialOptions::DEFAULT`].
    pub medial: MedialOptions,
}

impl Default for TopologyOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl TopologyOptions {
    /// The defaults, as a constant.
    pub const DEFAULT: Self = Self {
        connectivity: Connectivity::Eight,
        min_core_distance: 8.0,
        core_threshold: 0.05,
        suppress_inside_discs: true,
        medial_axis: false,
        medial: MedialOptions::DEFAULT,
    };

    /// Sets [`TopologyOptions::connectivity`].
    pub fn with_connectivity(mut self, value: Connectivity) -> Self {
        self.connectivity = value;
        self
    }

    /// Sets [`TopologyOptions::min_core_distance`].
    pub fn with_min_core_distance(mut self, value: f64) -> Self {
        self.min_core_distance = value;
        self
    }

    /// Sets [`TopologyOptions::core_threshold`].
    pub fn with_core_threshold(mut self, value: f64) -> Self {
        self.core_threshold = value;
        self
    }

    /// Sets [`TopologyOptions::suppress_inside_discs`].
    pub fn with_suppress_inside_discs(mut self, value: bool) -> Self {
        self.suppress_inside_discs = value;
        self
    }

    /// Sets [`TopologyOptions::medial_axis`].
    pub fn with_medial_axis(mut self, value: bool) -> Self {
        self.medial_axis = value;
        self
    }

    /// Sets [`TopologyOptions::medial`].
    pub fn with_medial(mut self, value: MedialOptions) -> Self {
        self.medial = value;
        self
    }

    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), TopoError> {
        let d = self.min_core_distance;
        if !d.is_finite() || d < 0.0 {
            return Err(TopoError::InvalidOption {
                name: "min_core_distance",
                value: d,
                expected: "a finite number >= 0",
            });
        }
        let t = self.core_threshold;
        if !(0.0..=1.0).contains(&t) {
            return Err(TopoError::InvalidOption {
                name: "core_threshold",
                value: t,
                expected: "a number in [0, 1]",
            });
        }
        if self.medial_axis {
            self.medial.validate()?;
        }
        Ok(())
    }
}

/// Errors of this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TopoError {
    /// The mask has no pixels.
    #[error("empty mask: {rows}×{cols} pixels (rows × cols); a topology needs at least one pixel")]
    EmptyMask {
        /// Number of rows.
        rows: usize,
        /// Number of columns.
        cols: usize,
    },
    /// Mask and distance raster differ in shape.
    #[error("shape mismatch: mask is {mask_rows}×{mask_cols} but the EDT is {edt_rows}×{edt_cols} (rows × cols)")]
    ShapeMismatch {
        /// Mask rows.
        mask_rows: usize,
        /// Mask columns.
        mask_cols: usize,
        /// EDT rows.
        edt_rows: usize,
        /// EDT columns.
        edt_cols: usize,
    },
    /// An option is out of range.
    #[error("option `{name}` = {value} is out of range: expected {expected}")]
    InvalidOption {
        /// Field name.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The accepted range.
        expected: &'static str,
    },
    /// The distance transform failed.
    #[error("distance transform failed: {0}")]
    Edt(String),
    /// A labelling computed beforehand used another connectivity than the options.
    #[error("the labelling was computed with {labelled:?}-connected foreground, the options ask for {expected:?}")]
    ConnectivityMismatch {
        /// Connectivity of the labelling.
        labelled: Connectivity,
        /// Connectivity of the options.
        expected: Connectivity,
    },
}

/// Everything stage T extracts from a mask; serialises to the `topology.json` of DESIGN §5
/// (`betti`, `euler`, `components`, `holes`, `cores`, `voids`, plus `width`, `height`,
/// `connectivity` and, when computed, `medial_axis`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Topology {
    /// Mask width (columns).
    pub width: usize,
    /// Mask height (rows).
    pub height: usize,
    /// Foreground connectivity used.
    pub connectivity: Connectivity,
    /// Betti numbers.
    pub betti: Betti,
    /// Euler number `b0 − b1`.
    pub euler: i64,
    /// Foreground components (raster order).
    pub components: Vec<Component>,
    /// Holes (raster order).
    pub holes: Vec<Hole>,
    /// Structural cores.
    pub cores: Vec<Core>,
    /// One void per hole, in hole order.
    pub voids: Vec<Void>,
    /// The medial axis, when requested.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub medial_axis: Option<MedialAxis>,
}

impl Topology {
    /// Pretty JSON (`topology.json`).
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string_pretty(self)
    }

    /// Cores of component `k`.
    pub fn cores_of(&self, k: usize) -> impl Iterator<Item = &Core> + '_ {
        self.cores.iter().filter(move |c| c.component == k)
    }
}

/// The stage boundary: anything that turns a mask and its EDT into a [`Topology`].
pub trait TopologyExtractor {
    /// Extracts the topology of `mask` given its EDT `edt` (same shape).
    fn extract(&self, mask: ArrayView2<bool>, edt: ArrayView2<f32>) -> Result<Topology, TopoError>;

    /// The connectivity under which this extractor can use a [`RunLabels`] computed
    /// beforehand (e.g. beside the EDT), or `None` (the default) if it cannot.
    fn labelling_connectivity(&self) -> Option<Connectivity> {
        None
    }

    /// [`TopologyExtractor::extract`] with the labelling of `mask` already computed under
    /// [`TopologyExtractor::labelling_connectivity`]. The default ignores it.
    fn extract_labelled(
        &self,
        mask: ArrayView2<bool>,
        edt: ArrayView2<f32>,
        labels: &RunLabels,
    ) -> Result<Topology, TopoError> {
        let _ = labels;
        self.extract(mask, edt)
    }
}

/// The extractor of this crate (components, holes, cores, voids, optional medial axis).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DefaultExtractor {
    /// Options.
    pub options: TopologyOptions,
}

impl DefaultExtractor {
    /// An extractor with the given options.
    pub fn new(options: TopologyOptions) -> Self {
        Self { options }
    }
}

impl TopologyExtractor for DefaultExtractor {
    fn extract(&self, mask: ArrayView2<bool>, edt: ArrayView2<f32>) -> Result<Topology, TopoError> {
        extract_with(mask, edt, &self.options)
    }

    fn labelling_connectivity(&self) -> Option<Connectivity> {
        Some(self.options.connectivity)
    }

    fn extract_labelled(
        &self,
        mask: ArrayView2<bool>,
        edt: ArrayView2<f32>,
        labels: &RunLabels,
    ) -> Result<Topology, TopoError> {
        extract_labelled(mask, edt, labels, &self.options)
    }
}

/// Computes the EDT of `mask` with `neusoga-edt` and extracts its topology.
pub fn analyze(mask: ArrayView2<bool>, options: &TopologyOptions) -> Result<Topology, TopoError> {
    options.validate()?;
    check_nonempty(mask)?;
    let edt = neusoga_edt::distance_transform(mask);
    extract_with(mask, edt.view(), options)
}

fn check_nonempty(mask: ArrayView2<bool>) -> Result<(), TopoError> {
    let (rows, cols) = mask.dim();
    if rows == 0 || cols == 0 {
        return Err(TopoError::EmptyMask { rows, cols });
    }
    Ok(())
}

/// Structural cores of `mask` from its EDT, with the labelling they refer to.
pub fn cores(
    mask: ArrayView2<bool>,
    edt: ArrayView2<f32>,
    options: &TopologyOptions,
) -> Result<(Vec<Core>, Labelling), TopoError> {
    options.validate()?;
    check_shapes(mask, edt)?;
    let lab = label(mask, options.connectivity);
    let cores = cores_with(mask, edt, &lab.components, &lab, options);
    Ok((cores, lab))
}

/// Structural cores given a labelling of `mask` computed beforehand with [`label`] under
/// `options.connectivity` (to reuse one labelling for several stages).
pub fn cores_with_labels(
    mask: ArrayView2<bool>,
    edt: ArrayView2<f32>,
    labelling: &Labelling,
    options: &TopologyOptions,
) -> Result<Vec<Core>, TopoError> {
    options.validate()?;
    check_shapes(mask, edt)?;
    same_shape(mask.dim(), labelling.labels.dim())?;
    Ok(cores_with(
        mask,
        edt,
        &labelling.components,
        labelling,
        options,
    ))
}

/// [`TopoError::ShapeMismatch`] unless `other` (an EDT or a labelling) has the mask's shape.
fn same_shape(mask: (usize, usize), other: (usize, usize)) -> Result<(), TopoError> {
    if mask == other {
        return Ok(());
    }
    let ((mask_rows, mask_cols), (edt_rows, edt_cols)) = (mask, other);
    Err(TopoError::ShapeMismatch {
        mask_rows,
        mask_cols,
        edt_rows,
        edt_cols,
    })
}

fn check_shapes(mask: ArrayView2<bool>, edt: ArrayView2<f32>) -> Result<(), TopoError> {
    check_nonempty(mask)?;
    same_shape(mask.dim(), edt.dim())?;
    Ok(())
}

fn cores_with(
    mask: ArrayView2<bool>,
    edt: ArrayView2<f32>,
    components: &[Component],
    lab: &dyn Members,
    options: &TopologyOptions,
) -> Vec<Core> {
    if components.is_empty() {
        return Vec::new();
    }
    // The largest radius is itself a local maximum: find all maxima once (no pre-pass for the
    // maximum), the relative threshold is applied in the selection.
    let largest = |p: &[Peak]| {
        p.iter()
            .fold(0.0f32, |a, q| if q.value > a { q.value } else { a })
    };
    let mut peaks = local_maxima(edt, 0.0);
    // A mask without background has an infinite EDT (SciPy semantics): measure the discs to the
    // outside of the image instead, so that radii stay finite.
    let replaced;
    let mut edt = edt;
    if largest(&peaks).is_infinite() {
        let opts = neusoga_edt::EdtOptions::DEFAULT;
        if let Ok(d) = neusoga_edt::object_distance_transform(mask, &opts) {
            replaced = d;
            edt = replaced.view();
            peaks = local_maxima(edt, 0.0);
        }
    }
    let component_of = |p: [usize; 2]| lab.component_at(p[0], p[1]);
    let params = cores::CoreParams {
        min_distance: options.min_core_distance,
        threshold: options.core_threshold,
        suppress_inside: options.suppress_inside_discs,
    };
    let mut out = cores::select_cores(&peaks, components.len(), component_of, params);
    // Components with no maximum above the threshold keep their deepest point.
    let mut has = vec![false; components.len()];
    for c in &out {
        has[c.component] = true;
    }
    let mut added = false;
    for comp in components {
        if has[comp.id] {
            continue;
        }
        if let Some((pixel, v)) = voids::deepest(
            |f| lab.component_pixels(comp, f),
            |r, c| {
                let v = edt[[r, c]];
                if v.is_nan() {
                    f32::NEG_INFINITY
                } else {
                    v
                }
            },
        ) {
            out.push(Core {
                center: pixel_center(pixel),
                pixel,
                radius: v.max(0.0) as f64,
                component: comp.id,
            });
            added = true;
        }
    }
    if added {
        out.sort_by(|a, b| {
            a.component
                .cmp(&b.component)
                .then(b.radius.total_cmp(&a.radius))
                .then(a.pixel[0].cmp(&b.pixel[0]))
                .then(a.pixel[1].cmp(&b.pixel[1]))
        });
    }
    out
}

/// [`DefaultExtractor::extract`] as a function.
pub fn extract_with(
    mask: ArrayView2<bool>,
    edt: ArrayView2<f32>,
    options: &TopologyOptions,
) -> Result<Topology, TopoError> {
    options.validate()?;
    check_shapes(mask, edt)?;
    // runs, not label images: the cores and voids look up only a few pixels and a few sets
    let lab = RunLabels::new(mask, options.connectivity);
    extract_runs(mask, edt, &lab, options)
}

/// [`extract_with`] given the run labelling of `mask` (computed with [`RunLabels::new`] under
/// `options.connectivity`, for instance concurrently with the EDT).
///
/// # Errors
/// [`TopoError::ShapeMismatch`] when the labelling or the EDT has another shape than the mask,
/// [`TopoError::ConnectivityMismatch`] when it was labelled under another connectivity, and the
/// errors of [`extract_with`].
pub fn extract_labelled(
    mask: ArrayView2<bool>,
    edt: ArrayView2<f32>,
    labels: &RunLabels,
    options: &TopologyOptions,
) -> Result<Topology, TopoError> {
    options.validate()?;
    check_shapes(mask, edt)?;
    same_shape(mask.dim(), labels.dim())?;
    if labels.connectivity() != options.connectivity {
        return Err(TopoError::ConnectivityMismatch {
            labelled: labels.connectivity(),
            expected: options.connectivity,
        });
    }
    extract_runs(mask, edt, labels, options)
}

fn extract_runs(
    mask: ArrayView2<bool>,
    edt: ArrayView2<f32>,
    lab: &RunLabels,
    options: &TopologyOptions,
) -> Result<Topology, TopoError> {
    // the voids depend only on the labelling: concurrently with the cores under `parallel`
    #[cfg(feature = "parallel")]
    let (cores, voids) = rayon::join(
        || cores_with(mask, edt, &lab.components, lab, options),
        || lab.voids(),
    );
    #[cfg(not(feature = "parallel"))]
    let (cores, voids) = (
        cores_with(mask, edt, &lab.components, lab, options),
        lab.voids(),
    );
    let medial_axis = if options.medial_axis {
        Some(medial_axis(mask, edt, &options.medial)?)
    } else {
        None
    };
    let betti = Betti {
        b0: lab.components.len(),
        b1: lab.holes.len(),
    };
    let (rows, cols) = mask.dim();
    Ok(Topology {
        width: cols,
        height: rows,
        connectivity: options.connectivity,
        betti,
        euler: betti.euler(),
        components: lab.components.clone(),
        holes: lab.holes.clone(),
        cores,
        voids,
        medial_axis,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array2;
    use proptest::prelude::*;

    /// A random mask with about `density` of its pixels set (also used by other modules' tests).
    pub(crate) fn random_mask(rows: usize, cols: usize, density: f64, seed: u64) -> Array2<bool> {
        let mut st = seed | 1;
        Array2::from_shape_fn((rows, cols), |_| {
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            ((st >> 11) as f64 / (1u64 << 53) as f64) < density
        })
    }

    proptest! {
        /// The run labelling answers every membership question as the label images do, so
        /// `extract_with` (runs) finds the cores and voids the image-based path finds.
        #[test]
        fn runs_agree_with_label_images(
            rows in 1usize..48, cols in 1usize..80, density in 0.0f64..1.0, seed in any::<u64>(),
            eight in any::<bool>(),
        ) {
            let mask = random_mask(rows, cols, density, seed);
            let conn = if eight { Connectivity::Eight } else { Connectivity::Four };
            let runs = RunLabels::new(mask.view(), conn);
            let images = label(mask.view(), conn);
            prop_assert_eq!(&runs.components, &images.components);
            prop_assert_eq!(&runs.holes, &images.holes);
            for r in 0..rows {
                for c in 0..cols {
                    prop_assert_eq!(runs.component_at(r, c), images.component_at(r, c));
                }
            }
            let pixels = |m: &dyn Members, comp: Option<&Component>, hole: Option<&Hole>| {
                let mut v = Vec::new();
                if let Some(k) = comp {
                    m.component_pixels(k, &mut |r, c| v.push((r, c)));
                }
                if let Some(h) = hole {
                    m.hole_runs_of(h, &mut |r, c0, c1| v.extend((c0..c1).map(|c| (r, c))));
                }
                v
            };
            for k in &images.components {
                prop_assert_eq!(pixels(&runs, Some(k), None), pixels(&images, Some(k), None));
            }
            for h in &images.holes {
                prop_assert_eq!(pixels(&runs, None, Some(h)), pixels(&images, None, Some(h)));
            }
            prop_assert_eq!(Members::hole_mask(&runs), images.hole_mask());
            let options = TopologyOptions {
                connectivity: conn,
                ..TopologyOptions::default()
            };
            let edt = neusoga_edt::distance_transform(mask.view());
            let topo = extract_with(mask.view(), edt.view(), &options).unwrap();
            prop_assert_eq!(
                &topo.cores,
                &cores_with_labels(mask.view(), edt.view(), &images, &options).unwrap()
            );
            prop_assert_eq!(&topo.voids, &voids::voids(mask.dim(), &images.holes, &images));
            let labelled = extract_labelled(mask.view(), edt.view(), &runs, &options).unwrap();
            prop_assert_eq!(&labelled, &topo);
            let by_trait = DefaultExtractor::new(options)
                .extract_labelled(mask.view(), edt.view(), &runs)
                .unwrap();
            prop_assert_eq!(&by_trait, &topo);
            for r in 0..rows {
                for c in 0..cols {
                    let h = images.hole_labels[[r, c]];
                    prop_assert_eq!(runs.hole_at(r, c), (h > 0).then(|| h as usize - 1));
                }
            }
        }
    }

    #[test]
    fn a_labelling_of_another_mask_or_connectivity_is_refused() {
        let mask = random_mask(20, 30, 0.5, 3);
        let edt = neusoga_edt::distance_transform(mask.view());
        let o = TopologyOptions::default();
        let four = RunLabels::new(mask.view(), Connectivity::Four);
        let e = extract_labelled(mask.view(), edt.view(), &four, &o).unwrap_err();
        assert!(matches!(e, TopoError::ConnectivityMismatch { .. }), "{e}");
        assert!(e.to_string().contains("Four"), "{e}");
        let other = random_mask(20, 31, 0.5, 3);
        let wrong = RunLabels::new(other.view(), o.connectivity);
        let e = extract_labelled(mask.view(), edt.view(), &wrong, &o).unwrap_err();
        assert!(
            matches!(e, TopoError::ShapeMismatch { edt_cols: 31, .. }),
            "{e}"
        );
        // an extractor that cannot take a labelling says so, and falls back to extract
        struct Plain;
        impl TopologyExtractor for Plain {
            fn extract(
                &self,
                mask: ArrayView2<bool>,
                edt: ArrayView2<f32>,
            ) -> Result<Topology, TopoError> {
                extract_with(mask, edt, &TopologyOptions::default())
            }
        }
        assert_eq!(Plain.labelling_connectivity(), None);
        assert_eq!(
            Plain
                .extract_labelled(mask.view(), edt.view(), &four)
                .unwrap(),
            extract_with(mask.view(), edt.view(), &o).unwrap()
        );
    }

    #[test]
    fn run_lookup_outside_the_mask_is_background() {
        let mask = Array2::from_elem((3, 40), true);
        let runs = RunLabels::new(mask.view(), Connectivity::Eight);
        assert_eq!(runs.component_at(1, 39), Some(0));
        assert_eq!(runs.component_at(1, 40), None);
        assert_eq!(runs.component_at(3, 0), None);
    }

    #[test]
    fn options_defaults_builders_and_validation() {
        assert_eq!(TopologyOptions::DEFAULT, TopologyOptions::default());
        assert_eq!(MedialOptions::DEFAULT, MedialOptions::default());
        let o = TopologyOptions::DEFAULT
            .with_connectivity(Connectivity::Four)
            .with_core_threshold(0.25)
            .with_medial_axis(true)
            .with_medial(MedialOptions::DEFAULT.with_prune(0.5));
        assert_eq!(o.connectivity, Connectivity::Four);
        assert_eq!(o.core_threshold, 0.25);
        assert!(o.medial_axis);
        assert_eq!(o.medial.prune, 0.5);
        assert_eq!(
            o.min_core_distance,
            TopologyOptions::DEFAULT.min_core_distance
        );
        assert!(o.validate().is_ok());
        let m = MedialOptions::DEFAULT.with_min_separation(3.0);
        assert_eq!(m.min_separation, 3.0);
        assert!(TopologyOptions::DEFAULT
            .with_min_core_distance(-1.0)
            .validate()
            .is_err());
        assert!(MedialOptions::DEFAULT
            .with_min_separation(0.5)
            .validate()
            .is_err());
    }
}
