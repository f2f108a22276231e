//! What a step reports besides its outputs: flags for degraded-but-valid results, and the
//! errors for which a step is refused (the model state is then left exactly as it was).

/// Flags raised by a step whose result is valid but degraded. Bitwise OR of the constants.
#[derive(Clone, Copy, PartialEq, Eq, Default, Debug, Hash)]
pub struct Flags(pub u32);

impl Flags {
    /// Nothing to report.
    pub const NONE: Flags = Flags(0);
    /// An input lay outside a table's abscissa; the table was evaluated at the nearest end.
    pub const TABLE_CLAMPED: Flags = Flags(1 << 0);
    /// Airspeed was below the model's minimum; reduced rates and c/V were computed at the
    /// minimum airspeed instead (documented at [`crate::flow::MIN_AIRSPEED_M_S`]).
    pub const LOW_AIRSPEED: Flags = Flags(1 << 1);
    /// A time delay asked for history older than its buffer holds; the oldest sample was used.
    pub const DELAY_HISTORY_SHORT: Flags = Flags(1 << 2);
    /// A network input lay outside the range seen in training (more than its scaling span).
    pub const NETWORK_EXTRAPOLATED: Flags = Flags(1 << 3);
    /// A reduced rate (q c/2V or alphadot c/2V) exceeded [`crate::flow::MAX_REDUCED_RATE`] in
    /// magnitude and was limited to it (no physical motion comes near; it keeps every model
    /// finite for any finite input).
    pub const RATE_LIMITED: Flags = Flags(1 << 4);

    /// True when every flag of `other` is set in `self`.
    #[inline]
    pub const fn contains(self, other: Flags) -> bool {
        self.0 & other.0 == other.0
    }
    /// True when no flag is set.
    #[inline]
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }
    /// Union of two flag sets.
    #[inline]
    pub const fn union(self, other: Flags) -> Flags {
        Flags(self.0 | other.0)
    }
    /// Set the flags of `other` in `self` when `cond` holds.
    #[inline]
    pub fn set_if(&mut self, cond: bool, other: Flags) {
        if cond {
            self.0 |= other.0;
        }
    }
}

impl core::ops::BitOr for Flags {
    type Output = Flags;
    fn bitor(self, rhs: Flags) -> Flags {
        self.union(rhs)
    }
}

impl core::ops::BitOrAssign for Flags {
    fn bitor_assign(&mut self, rhs: Flags) {
        self.0 |= rhs.0;
    }
}

/// Why a step was refused. The model's state is unchanged after any of these.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Hash)]
pub enum StepError {
    /// An input was NaN or infinite.
    NonFiniteInput,
    /// The step size was not a finite number greater than zero.
    InvalidStepSize,
    /// A run-time parameter (reference length, a tuned characteristic time) was out of
    /// range: the reference length must be finite and > 0, tau1 finite and >= 0, tau2 finite.
    InvalidParameter,
}

impl core::fmt::Display for StepError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            StepError::NonFiniteInput => f.write_str("an input is NaN or infinite"),
            StepError::InvalidStepSize => f.write_str("the step size is not finite and positive"),
            StepError::InvalidParameter => {
                f.write_str("a parameter (reference length or characteristic time) is out of range")
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for StepError {}
