//! Contour tracing, scale-space fusion and closed-ring Douglas-Peucker. Will hold stage G; not built yet.
