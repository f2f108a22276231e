//! FMI 2.0 and FMI 3.0 co-simulation over hialpha-core (filled by the FMU issue).
