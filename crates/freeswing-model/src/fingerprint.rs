//! A chain's fingerprint: 64 bits that differ between arms that could answer differently, the
//! same on every platform and in every build, so that results computed apart (a volume's parts
//! on several machines, a trace kept on disk) can be checked to belong to one arm.

use crate::chain::Chain;
use crate::joint::JointKind;
use crate::spatial::Pose;

/// A chain's fingerprint ([`Chain::fingerprint`]), shown as 16 lower-case hex digits.
///
/// It is FNV-1a (64 bits: offset basis `0xcbf29ce484222325`, prime `0x100000001b3`) of this
/// byte encoding of everything that enters the physics, in order:
///
/// 1. the tag `freeswing-chain/1` and the number of joints (a little-endian `u64`);
/// 2. per joint from the base: its kind (one byte, 0 revolute, 1 prismatic); its origin's
///    rotation (nine entries, row by row) and translation; its unit axis; its link offset's
///    rotation and translation; the link's mass, centre of mass and inertia (a byte 0 for none,
///    or 1 and its nine entries row by row); its spring (0, or 1, stiffness and rest angle);
///    its limits (0, or 1, lower and upper);
/// 3. gravity and the tip point.
///
/// Every number is an `f64`'s IEEE-754 bits as a little-endian `u64`, with `-0.0` written as
/// `0.0`. Names (the arm's and its joints') are not part of it: a renamed arm answers the
/// same. Two chains with one fingerprint are, but for a 64-bit collision, the same arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Fingerprint(pub u64);

impl std::fmt::Display for Fingerprint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:016x}", self.0)
    }
}

impl std::str::FromStr for Fingerprint {
    type Err = NotAFingerprint;
    /// Exactly 16 hex digits (as [`Fingerprint`]'s `Display` writes them).
    fn from_str(s: &str) -> Result<Fingerprint, Self::Err> {
        if s.len() != 16 || !s.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err(NotAFingerprint);
        }
        u64::from_str_radix(s, 16)
            .map(Fingerprint)
            .map_err(|_| NotAFingerprint)
    }
}

/// A text that is not a fingerprint's 16 hex digits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("not a fingerprint: 16 hex digits")]
pub struct NotAFingerprint;

/// As its 16 hex digits, so that a document shows what a table does.
impl serde::Serialize for Fingerprint {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> serde::Deserialize<'de> for Fingerprint {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Fingerprint, D::Error> {
        let text = String::deserialize(d)?;
        text.parse().map_err(|_| {
            serde::de::Error::custom(format!("the fingerprint {text:?} is not 16 hex digits"))
        })
    }
}

/// FNV-1a, 64 bits.
struct Fnv(u64);

impl Fnv {
    fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn byte(&mut self, b: u8) {
        self.bytes(&[b]);
    }
    fn number(&mut self, v: f64) {
        let v = if v == 0.0 { 0.0 } else { v };
        self.bytes(&v.to_bits().to_le_bytes());
    }
    fn numbers<'a>(&mut self, vs: impl IntoIterator<Item = &'a f64>) {
        for v in vs {
            self.number(*v);
        }
    }
    fn pose(&mut self, p: &Pose) {
        let r = p.rotation.matrix();
        for i in 0..3 {
            for j in 0..3 {
                self.number(r[(i, j)]);
            }
        }
        self.numbers(p.translation.vector.iter());
    }
}

pub(crate) fn fingerprint(chain: &Chain) -> Fingerprint {
    let mut h = Fnv(0xcbf2_9ce4_8422_2325);
    h.bytes(b"freeswing-chain/1");
    h.bytes(&(chain.joints().len() as u64).to_le_bytes());
    for j in chain.joints() {
        h.byte(match j.kind() {
            JointKind::Revolute => 0,
            JointKind::Prismatic => 1,
        });
        h.pose(j.origin());
        h.numbers(j.axis().iter());
        h.pose(j.link_offset());
        let link = j.link();
        h.number(link.mass);
        h.numbers(link.com.iter());
        match &link.inertia {
            None => h.byte(0),
            Some(m) => {
                h.byte(1);
                for i in 0..3 {
                    for k in 0..3 {
                        h.number(m[(i, k)]);
                    }
                }
            }
        }
        match j.spring() {
            None => h.byte(0),
            Some(s) => {
                h.byte(1);
                h.number(s.stiffness);
                h.number(s.rest);
            }
        }
        match j.limits() {
            None => h.byte(0),
            Some(l) => {
                h.byte(1);
                h.number(l.lower);
                h.number(l.upper);
            }
        }
    }
    h.numbers(chain.gravity().iter());
    h.numbers(chain.tip().iter());
    Fingerprint(h.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::embedded;

    #[test]
    fn fnv_1a_matches_its_published_values() {
        // The FNV test vectors: "" and "a".
        let mut h = Fnv(0xcbf2_9ce4_8422_2325);
        assert_eq!(h.0, 0xcbf2_9ce4_8422_2325);
        h.bytes(b"a");
        assert_eq!(h.0, 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn the_fingerprint_is_of_the_physics_not_the_names() {
        let arm = embedded::load("paper-planar").unwrap();
        let print = arm.fingerprint();
        assert_eq!(print, arm.clone().fingerprint());
        assert_eq!(print.to_string().len(), 16);
        assert_eq!(print.to_string().parse::<Fingerprint>(), Ok(print));
        // Gravity changes the physics.
        let turned = arm.with_gravity(crate::Vec3::new(-9.81, 0.0, 0.0)).unwrap();
        assert_ne!(turned.fingerprint(), print);
        // Every embedded arm has its own.
        let names: Vec<&str> = embedded::names().collect();
        let prints: std::collections::BTreeSet<_> = names
            .iter()
            .map(|n| embedded::load(n).unwrap().fingerprint())
            .collect();
        assert_eq!(prints.len(), names.len());
    }

    #[test]
    fn a_fingerprint_travels_as_its_hex_digits_and_nothing_else_reads_as_one() {
        let print = Fingerprint(0x00ab_cdef_0123_4567);
        let text = serde_json::to_string(&print).unwrap();
        assert_eq!(text, "\"00abcdef01234567\"");
        assert_eq!(serde_json::from_str::<Fingerprint>(&text).unwrap(), print);
        for bad in [
            "\"abc\"",
            "\"00abcdef0123456g\"",
            "\"+0abcdef01234567\"",
            "17",
        ] {
            assert!(serde_json::from_str::<Fingerprint>(bad).is_err(), "{bad}");
        }
    }
}
