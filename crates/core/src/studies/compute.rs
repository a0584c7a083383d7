//! The names of [`Compute`], what each point of a study computes: one
//! grammar for the CLI's `study --compute`, Python's `compute=` and any
//! serialized study (serde), read by [`FromStr`].
//!
//! Canonical names: `critical_mach`, `frequencies`, `both`, `lco` (as written by
//! [`Compute::as_str`], `Display` and serde); `critical-mach` and
//! `flutter` are read as `critical_mach`.

use crate::error::Error;
pub use crate::studies::study::Compute;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;
use std::str::FromStr;

impl Compute {
    /// Every choice, in the order the names list them.
    pub const ALL: [Compute; 4] = [Compute::CriticalMach, Compute::Frequencies, Compute::Both, Compute::Lco];

    /// The canonical name: `critical_mach`, `frequencies` or `both`.
    pub fn as_str(self) -> &'static str {
        match self {
            Compute::CriticalMach => "critical_mach",
            Compute::Frequencies => "frequencies",
            Compute::Both => "both",
            Compute::Lco => "lco",
        }
    }

    /// The other names read as this choice (`critical-mach`, `flutter`).
    pub fn aliases(self) -> &'static [&'static str] {
        match self {
            Compute::CriticalMach => &["critical-mach", "flutter"],
            Compute::Frequencies | Compute::Both | Compute::Lco => &[],
        }
    }
}

impl fmt::Display for Compute {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Compute {
    type Err = Error;

    /// A canonical name or an alias; anything else is refused naming the
    /// key `compute`, the value and the names it takes.
    fn from_str(s: &str) -> Result<Compute, Error> {
        Compute::ALL.into_iter().find(|c| c.as_str() == s || c.aliases().contains(&s)).ok_or_else(|| {
            Error::invalid("compute", s, "must be critical_mach (or critical-mach, flutter), frequencies, both or lco")
        })
    }
}

impl Serialize for Compute {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for Compute {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Compute, D::Error> {
        let name = String::deserialize(d)?;
        name.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_and_aliases_are_accepted() {
        for c in Compute::ALL {
            assert_eq!(c.as_str().parse::<Compute>().unwrap(), c);
            assert_eq!(c.to_string(), c.as_str());
            let json = serde_json::to_string(&c).unwrap();
            assert_eq!(json, format!("\"{}\"", c.as_str()));
            assert_eq!(serde_json::from_str::<Compute>(&json).unwrap(), c);
        }
        assert_eq!("critical-mach".parse::<Compute>().unwrap(), Compute::CriticalMach);
        assert_eq!("flutter".parse::<Compute>().unwrap(), Compute::CriticalMach);
    }

    #[test]
    fn an_unknown_name_is_refused_naming_the_key_and_value() {
        let e = "eigen".parse::<Compute>().unwrap_err();
        assert_eq!(e.parts().map(|p| (p.0, p.1)), Some(("compute", "eigen")));
        assert!(serde_json::from_str::<Compute>("\"Both\"").is_err());
    }
}
