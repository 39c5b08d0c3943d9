//! The aerodynamic coefficients a loop file may hold, by one name each.

use serde::{Deserialize, Serialize};

/// An aerodynamic force or moment coefficient, as named in loop files, harmonics tables and
/// fit inputs (`cl`, `cm`, ...).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Coefficient {
    /// Lift coefficient C_L.
    Cl,
    /// Quarter-chord pitching-moment coefficient C_M.
    Cm,
    /// Normal-force coefficient C_N.
    Cn,
    /// Drag coefficient C_D.
    Cd,
    /// Chord-force coefficient C_C.
    Cc,
    /// Tangential-force coefficient C_T.
    Ct,
}

impl Coefficient {
    /// Every coefficient, in the order loop files are searched for them.
    pub const ALL: [Coefficient; 6] = [
        Coefficient::Cl,
        Coefficient::Cm,
        Coefficient::Cn,
        Coefficient::Cd,
        Coefficient::Cc,
        Coefficient::Ct,
    ];

    /// The name in files (`cl`, `cm`, `cn`, `cd`, `cc`, `ct`).
    pub fn name(self) -> &'static str {
        match self {
            Coefficient::Cl => "cl",
            Coefficient::Cm => "cm",
            Coefficient::Cn => "cn",
            Coefficient::Cd => "cd",
            Coefficient::Cc => "cc",
            Coefficient::Ct => "ct",
        }
    }

    /// The coefficient a (case-insensitive) name stands for, if any.
    pub fn parse(name: &str) -> Option<Self> {
        let name = name.trim();
        Self::ALL
            .into_iter()
            .find(|c| c.name().eq_ignore_ascii_case(name))
    }

    /// Whether the ONERA fit has a section for it: lift (`cl`), moment (`cm`) and normal
    /// force (`cn`, fitted with the lift's equations).
    pub fn is_fitted(self) -> bool {
        matches!(self, Coefficient::Cl | Coefficient::Cm | Coefficient::Cn)
    }
}

impl std::fmt::Display for Coefficient {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A coefficient compares equal to its name (`c.coefficient == "cl"`).
impl PartialEq<&str> for Coefficient {
    fn eq(&self, other: &&str) -> bool {
        self.name() == *other
    }
}

/// A name compares equal to its coefficient.
impl PartialEq<Coefficient> for &str {
    fn eq(&self, other: &Coefficient) -> bool {
        *self == other.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for c in Coefficient::ALL {
            assert_eq!(Coefficient::parse(c.name()), Some(c));
            assert_eq!(Coefficient::parse(&c.name().to_uppercase()), Some(c));
        }
        assert_eq!(Coefficient::parse("cx"), None);
    }
}
