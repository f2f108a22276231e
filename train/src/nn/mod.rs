//! Neural-network training (Levenberg-Marquardt with Bayesian regularization), in progress.
