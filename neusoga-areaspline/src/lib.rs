//! The Implicit Area Spline. Will hold stage S; not built yet.
