//! Exact Euclidean distance transform. (Being built: see issue 2.)
