//! C ABI over hialpha-core (filled by the C ABI issue).
