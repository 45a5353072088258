//! The coordinate axes x, y, z of a frame (Γ_TRA, Γ', a mount's principal frame Γ''), by name
//! rather than by index.

use std::fmt;

/// A coordinate axis: the component of a 3-vector and the row or column of a 3 × 3 matrix it
/// indexes, and the letter it has in parameter and kernel input names (`gy_m2`,
/// `kz_m4_n_per_m`, `rx_g1g2_m`). Ordered x < y < z, as the indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    /// The component of a 3-vector, the row or column of a 3 × 3 matrix.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The axis of component `index`; `None` past z.
    pub fn from_index(index: usize) -> Option<Axis> {
        Self::ALL.get(index).copied()
    }

    /// The letter in names: `x`, `y` or `z`.
    pub fn name(self) -> char {
        match self {
            Axis::X => 'x',
            Axis::Y => 'y',
            Axis::Z => 'z',
        }
    }

    /// The axis named by `letter`; `None` for any other character.
    pub fn from_name(letter: char) -> Option<Axis> {
        Self::ALL.into_iter().find(|a| a.name() == letter)
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::Axis;

    #[test]
    fn index_and_name_read_back() {
        for (i, a) in Axis::ALL.into_iter().enumerate() {
            assert_eq!(a.index(), i);
            assert_eq!(Axis::from_index(i), Some(a));
            assert_eq!(Axis::from_name(a.name()), Some(a));
            assert_eq!(a.to_string(), a.name().to_string());
        }
        assert_eq!(Axis::from_index(3), None);
        assert_eq!(Axis::from_name('w'), None);
        assert_eq!(Axis::ALL.map(Axis::name).iter().collect::<String>(), "xyz");
    }
}
