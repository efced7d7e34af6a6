//! The set of constraints held with equality, as a bit set.

/// A set of constraint numbers below 64 (rows `0..M`, upper bounds `M..M+N`,
/// lower bounds `M+N..M+2N`; the small solver needs `M + 2N ≤ 64`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ActiveSet(u64);

impl ActiveSet {
    /// No constraint: a cold start.
    pub const EMPTY: Self = Self(0);

    /// Whether constraint `i` is in the set.
    pub fn contains(self, i: usize) -> bool {
        i < 64 && self.0 & (1 << i) != 0
    }

    /// Adds constraint `i` (numbers from 64 on are ignored: no solver has them).
    pub fn insert(&mut self, i: usize) {
        if i < 64 {
            self.0 |= 1 << i;
        }
    }

    /// Removes constraint `i`.
    pub fn remove(&mut self, i: usize) {
        if i < 64 {
            self.0 &= !(1 << i);
        }
    }

    /// How many constraints the set holds.
    pub fn len(self) -> usize {
        self.0.count_ones() as usize
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The constraint numbers, in increasing order.
    pub fn iter(self) -> impl Iterator<Item = usize> {
        (0..64).filter(move |&i| self.contains(i))
    }
}
