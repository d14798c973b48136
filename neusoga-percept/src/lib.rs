//! Topology-guided perception (the Segmenter trait and its backends). Will hold stage P; not built yet.
