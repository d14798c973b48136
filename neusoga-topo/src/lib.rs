//! Topological abstraction (components, holes, Betti numbers, cores, voids). Will hold stage T; not built yet.
