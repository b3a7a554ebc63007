//! What a claim expects of its measured value, and whether it holds.

use super::error::LessonResult;
use super::fields::Fields;

/// `expect` ± `tol`, a bound, an interval, or (for `compare`'s `a>b`,
/// `a<b`) the relation itself, measured as 1 when true and 0 when false.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Expectation {
    Near { expect: f64, tol: f64 },
    AtLeast(f64),
    AtMost(f64),
    Between(f64, f64),
    Relation(Order),
}

/// The order relation of a `compare` claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    Greater,
    Less,
}

/// The expectation keys, one of which a claim gives.
pub const EXPECTATION_KEYS: [&str; 4] = ["expect", "at_least", "at_most", "between"];

impl Expectation {
    /// Reads the one expectation of a claim (`expect` needs `tol`).
    pub fn read(f: &mut Fields) -> LessonResult<Expectation> {
        let given: Vec<&str> = EXPECTATION_KEYS.iter().copied().filter(|k| f.has(k)).collect();
        match given.as_slice() {
            [] => Err(f.error(
                "expect",
                "missing: give \"expect\" with \"tol\", or one of \"at_least\", \"at_most\", \"between\"",
            )),
            ["expect"] => {
                let expect = f.f64("expect")?.unwrap_or_default();
                let tol = f
                    .f64("tol")?
                    .ok_or_else(|| f.error("tol", "missing (\"expect\" needs a tolerance)"))?;
                if tol < 0.0 {
                    return Err(f.error("tol", format!("{tol} is below the allowed minimum 0")));
                }
                Ok(Expectation::Near { expect, tol })
            }
            ["at_least"] => Ok(Expectation::AtLeast(f.f64("at_least")?.unwrap_or_default())),
            ["at_most"] => Ok(Expectation::AtMost(f.f64("at_most")?.unwrap_or_default())),
            ["between"] => {
                let (lo, hi) = f.interval("between")?.unwrap_or_default();
                Ok(Expectation::Between(lo, hi))
            }
            many => Err(f.error(
                many[1],
                format!("give one expectation, not {}", many.join(" and ")),
            )),
        }
    }

    pub fn holds(&self, value: f64) -> bool {
        match *self {
            Expectation::Near { expect, tol } => (value - expect).abs() <= tol,
            Expectation::AtLeast(x) => value >= x,
            Expectation::AtMost(x) => value <= x,
            Expectation::Between(lo, hi) => (lo..=hi).contains(&value),
            Expectation::Relation(_) => value == 1.0,
        }
    }

    /// The expectation in words, e.g. `40 ± 0.5`, `≥ 0.9`, `in [1, 2]`, `a > b`.
    pub fn describe(&self) -> String {
        match *self {
            Expectation::Near { expect, tol } => format!("{} ± {}", number(expect), number(tol)),
            Expectation::AtLeast(x) => format!("≥ {}", number(x)),
            Expectation::AtMost(x) => format!("≤ {}", number(x)),
            Expectation::Between(lo, hi) => format!("in [{}, {}]", number(lo), number(hi)),
            Expectation::Relation(Order::Greater) => "a > b".into(),
            Expectation::Relation(Order::Less) => "a < b".into(),
        }
    }
}

/// A number for people: four significant digits, plain or in e-notation.
pub fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if (1e-3..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_as_people_write_them() {
        assert_eq!(number(40.0), "40");
        assert_eq!(number(40.0234), "40.02");
        assert_eq!(number(0.5), "0.5");
        assert_eq!(number(33.333333), "33.33");
        assert_eq!(number(-0.012345), "-0.01235");
        assert_eq!(number(2.5e-6), "2.500e-6");
        assert_eq!(number(0.0), "0");
    }

    #[test]
    fn each_expectation_holds_on_its_bounds() {
        let near = Expectation::Near {
            expect: 40.0,
            tol: 0.5,
        };
        assert!(near.holds(40.5) && near.holds(39.5) && !near.holds(40.51));
        assert!(Expectation::AtLeast(1.0).holds(1.0) && !Expectation::AtLeast(1.0).holds(0.99));
        assert!(Expectation::AtMost(1.0).holds(1.0) && !Expectation::AtMost(1.0).holds(1.01));
        let b = Expectation::Between(1.0, 2.0);
        assert!(b.holds(1.0) && b.holds(2.0) && !b.holds(2.01));
        assert!(Expectation::Relation(Order::Less).holds(1.0));
        assert!(!Expectation::Relation(Order::Less).holds(0.0));
        assert_eq!(near.describe(), "40 ± 0.5");
        assert_eq!(b.describe(), "in [1, 2]");
    }
}
