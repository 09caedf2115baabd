//! Fitting Gaussian mixture models: seeded k-means++ initialisation and EM.

pub mod em;
pub mod kmeans;
