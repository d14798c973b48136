//! Observations: masks, images, point clouds, meshes and COCO annotations turned into binary
//! masks with a pixel → world frame. (Being built.)
