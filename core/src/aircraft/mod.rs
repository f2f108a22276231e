//! Six-degree-of-freedom aircraft (in progress).
