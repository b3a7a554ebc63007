//! Every model parameter under its id, with unit, default, range and meaning
//! (docs/MODEL.md §2). This one table is what the CLI prints, what the
//! page's controls are built from and what validation reads.

use crate::error::{Error, Result};

/// One row of the parameter table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    pub id: &'static str,
    pub symbol: &'static str,
    pub unit: &'static str,
    /// `None` for a derived parameter (computed from others unless set).
    pub default: Option<f64>,
    pub min: f64,
    pub max: f64,
    pub meaning: &'static str,
}

impl ParamSpec {
    /// Refuses NaN, infinities and values outside `[min, max]`, naming the id.
    pub fn check(&self, value: f64) -> Result<f64> {
        if !value.is_finite() || value < self.min || value > self.max {
            let unit = if self.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", self.unit)
            };
            return Err(Error::new(
                self.id,
                format!(
                    "{value} is outside the allowed range [{}, {}]{unit}",
                    self.min, self.max
                ),
            ));
        }
        Ok(value)
    }
}

/// Declares the plain parameters once: the struct fields, their defaults,
/// the table rows and id lookup all come from this list, so they cannot
/// drift apart.
macro_rules! parameters {
    ($($id:ident: $symbol:literal, $unit:literal, $default:expr, [$min:expr, $max:expr], $meaning:literal;)*) => {
        /// The model's parameters in SI units (conicity in degrees, as users give it).
        #[derive(Debug, Clone, PartialEq)]
        pub struct Params {
            $(pub $id: f64,)*
            /// Effective rail mass; `None` derives it as Area·ρ·dist.
            pub m_rail: Option<f64>,
            /// Longitudinal roughness for the CoF; `None` follows r_max/√2.
            pub sigma_long: Option<f64>,
        }

        impl Default for Params {
            fn default() -> Self {
                Params { $($id: $default,)* m_rail: None, sigma_long: None }
            }
        }

        const PLAIN: &[ParamSpec] = &[
            $(ParamSpec { id: stringify!($id), symbol: $symbol, unit: $unit, default: Some($default),
                          min: $min, max: $max, meaning: $meaning },)*
        ];

        impl Params {
            fn plain_mut(&mut self, id: &str) -> Option<&mut f64> {
                match id { $(stringify!($id) => Some(&mut self.$id),)* _ => None }
            }
            fn plain(&self, id: &str) -> Option<f64> {
                match id { $(stringify!($id) => Some(self.$id),)* _ => None }
            }
        }
    };
}

parameters! {
    m_body: "M_b", "kg", 4500.0, [1.0, 1e6], "body mass (1/8 locomotive)";
    m_wheel: "M_w", "kg", 800.0, [1.0, 1e5], "half wheelset mass";
    j_wheel: "J_w", "kg·m²", 480.0, [0.1, 1e5], "half wheelset yaw inertia";
    k_vertical: "K_b", "N/m", 550e3, [1e3, 1e10], "vertical suspension stiffness";
    c_vertical: "C_b", "N·s/m", 35e3, [0.0, 1e8], "vertical suspension damping";
    k_lateral: "K_lat", "N/m", 2300e3, [1e3, 1e10], "lateral suspension stiffness";
    c_lateral: "C_lat", "N·s/m", 10e3, [0.0, 1e8], "lateral suspension damping";
    k_yaw: "K_θ", "N·m/rad", 2500e3, [1e3, 1e10], "yaw suspension stiffness (as printed)";
    c_yaw: "C_θ", "N·m·s/rad", 5e3, [0.0, 1e8], "yaw suspension damping (as printed)";
    rail_area: "Area", "m²", 0.0084, [1e-4, 0.1], "rail cross-section";
    sleeper_distance: "dist", "m", 0.6, [0.1, 2.0], "sleeper distance (concrete)";
    k_pad: "K_pad", "N/m", 110e6, [0.0, 1e10], "rail pad stiffness, maximum";
    c_pad: "C_pad", "N·s/m", 98e3, [0.0, 1e8], "rail pad damping, maximum";
    k_sleeper: "K_sleeper", "N/m", 100e6, [0.0, 1e10], "sleeper stiffness, maximum";
    c_sleeper: "C_sleeper", "N·s/m", 98e3, [0.0, 1e8], "sleeper damping, maximum";
    k_ballast: "K_ballast", "N/m", 200e6, [1e5, 1e10], "ballast stiffness";
    c_ballast: "C_ballast", "N·s/m", 245e3, [0.0, 1e8], "ballast damping";
    density: "ρ", "kg/m³", 7850.0, [1000.0, 20000.0], "steel density";
    poisson: "ν", "", 0.3, [0.0, 0.5], "Poisson ratio of steel";
    young: "E", "Pa", 2.1e11, [1e9, 1e12], "Young's modulus of steel";
    shear: "G", "Pa", 0.77e11, [1e9, 1e12], "shear modulus of steel";
    train_speed: "V", "m/s", 20.0, [0.5, 150.0], "train speed";
    wavelength: "γ", "m", 0.5, [0.01, 10.0], "rail roughness wavelength";
    marr: "r_max", "m", 20e-6, [0.0, 1e-3], "maximum amplitude of rail roughness (MARR)";
    conicity: "λ", "°", 2.86, [0.0, 10.0], "wheel conicity, in degrees (1:20 = 2.86°)";
    wheel_radius: "r_o", "m", 0.46, [0.2, 1.5], "mean wheel rolling radius";
    half_gauge: "l_o", "m", 0.72365, [0.3, 1.5], "half gauge";
    gravity: "g", "m/s²", 9.81, [0.1, 30.0], "gravity";
    c1: "c1", "", 2.31, [0.0, 100.0], "CoF slip coefficient c1";
    c2: "c2", "", 7.0, [0.0, 1e4], "CoF slip exponent coefficient c2";
    c3: "c3", "", 0.322, [0.0, 1e4], "CoF slip contact-resistance coefficient c3";
    c4: "c4", "", 7.0, [0.0, 100.0], "CoF stick coefficient c4";
    c5: "c5", "", 33800.0, [0.0, 1e7], "CoF stick contact-resistance coefficient c5";
    d: "d", "", 0.0245, [0.0, 10.0], "CoF contact-resistance constant d";
    sigma_lat: "σ_lat", "m", 0.0, [0.0, 1e-3], "lateral roughness for the CoF (the paper has none)";
    t_end: "T_end", "s", 4.0, [0.01, 60.0], "simulated time";
    sample_rate: "f_s", "Hz", 525.0, [10.0, 20000.0], "output sampling rate";
    init_z_b: "z_b(0)", "m", 0.0, [-0.1, 0.1], "initial body displacement";
    init_dz_b: "ż_b(0)", "m/s", 0.4, [-10.0, 10.0], "initial body velocity";
    init_z_w: "z_w(0)", "m", 0.0, [-0.1, 0.1], "initial wheel displacement";
    init_dz_w: "ż_w(0)", "m/s", 0.4, [-10.0, 10.0], "initial wheel velocity";
    init_z_r: "z_r(0)", "m", 0.0, [-0.1, 0.1], "initial rail displacement";
    init_dz_r: "ż_r(0)", "m/s", 0.4, [-10.0, 10.0], "initial rail velocity";
    init_y: "y(0)", "m", 0.0, [-0.01, 0.01], "initial lateral displacement";
    init_dy: "ẏ(0)", "m/s", 0.4, [-10.0, 10.0], "initial lateral velocity";
    init_psi: "ψ(0)", "rad", 0.0, [-0.1, 0.1], "initial yaw angle";
    init_dpsi: "ψ̇(0)", "rad/s", 0.4, [-10.0, 10.0], "initial yaw rate";
}

const M_RAIL: ParamSpec = ParamSpec {
    id: "m_rail",
    symbol: "M_r",
    unit: "kg",
    default: None,
    min: 0.1,
    max: 1e5,
    meaning: "effective rail mass; derived as Area·ρ·dist (39.56 kg) unless set",
};

const SIGMA_LONG: ParamSpec = ParamSpec {
    id: "sigma_long",
    symbol: "σ_long",
    unit: "m",
    default: None,
    min: 0.0,
    max: 1e-3,
    meaning: "longitudinal roughness for the CoF; follows r_max/√2 unless set (then frozen)",
};

/// The whole table, in a stable order: the plain parameters, then the two
/// derived ones placed after what they derive from.
pub fn parameters() -> impl Iterator<Item = &'static ParamSpec> {
    PLAIN.iter().chain([&M_RAIL, &SIGMA_LONG])
}

/// The row for `id`, or an error naming the unknown id.
pub fn spec(id: &str) -> Result<&'static ParamSpec> {
    parameters()
        .find(|s| s.id == id)
        .ok_or_else(|| Error::new(id, "no such parameter (`wheelrail params` lists them)"))
}

impl Params {
    /// The value of `id` in use, deriving M_r and σ_long when not set.
    pub fn get(&self, id: &str) -> Result<f64> {
        match id {
            "m_rail" => Ok(self.rail_mass()),
            "sigma_long" => Ok(self.sigma_long_in_use()),
            _ => self.plain(id).ok_or_else(|| spec(id).unwrap_err()),
        }
    }

    /// Sets `id` after checking the value against its range.
    pub fn set(&mut self, id: &str, value: f64) -> Result<()> {
        let value = spec(id)?.check(value)?;
        match id {
            "m_rail" => self.m_rail = Some(value),
            "sigma_long" => self.sigma_long = Some(value),
            _ => *self.plain_mut(id).expect("spec() found a plain id") = value,
        }
        Ok(())
    }

    /// Checks every value against its range (fields are public, so a
    /// caller may have written them directly).
    pub fn validate(&self) -> Result<()> {
        for s in PLAIN {
            s.check(self.plain(s.id).expect("table and struct agree"))?;
        }
        if let Some(m) = self.m_rail {
            M_RAIL.check(m)?;
        }
        if let Some(s) = self.sigma_long {
            SIGMA_LONG.check(s)?;
        }
        Ok(())
    }

    /// **Decision (rail mass)**, docs/MODEL.md §2: M_r = Area·ρ·dist unless set, so
    /// an uncertain sleeper distance moves the rail mass (Eq. 3.153).
    pub fn rail_mass(&self) -> f64 {
        self.m_rail
            .unwrap_or(self.rail_area * self.density * self.sleeper_distance)
    }

    /// **Decision (roughness σ)**, docs/MODEL.md §9: σ_long is the RMS of the rail
    /// roughness, r_max/√2, following the r_max in use unless set.
    pub fn sigma_long_in_use(&self) -> f64 {
        self.sigma_long.unwrap_or(self.marr / std::f64::consts::SQRT_2)
    }

    /// The initial state vector in the order of docs/MODEL.md §1.
    pub fn initial_state(&self) -> [f64; 10] {
        [
            self.init_z_b,
            self.init_dz_b,
            self.init_z_w,
            self.init_dz_w,
            self.init_z_r,
            self.init_dz_r,
            self.init_y,
            self.init_dy,
            self.init_psi,
            self.init_dpsi,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_default_is_inside_its_range() {
        Params::default().validate().unwrap();
        for s in parameters() {
            let v = Params::default().get(s.id).unwrap();
            s.check(v).unwrap();
        }
    }

    #[test]
    fn derived_rail_mass_is_area_density_distance() {
        let p = Params::default();
        assert!((p.rail_mass() - 0.0084 * 7850.0 * 0.6).abs() < 1e-12);
        assert!((p.rail_mass() - 39.564).abs() < 1e-3);
    }

    #[test]
    fn refusals_name_the_parameter_value_and_range() {
        let mut p = Params::default();
        let e = p.set("m_wheel", -1.0).unwrap_err();
        assert_eq!(e.field, "m_wheel");
        assert!(
            e.message.contains("-1") && e.message.contains("[1, 100000]"),
            "{e}"
        );
        assert_eq!(p.set("train_speed", f64::NAN).unwrap_err().field, "train_speed");
        assert_eq!(p.set("marr", f64::INFINITY).unwrap_err().field, "marr");
        assert_eq!(
            p.set("no_such_parameter", 1.0).unwrap_err().field,
            "no_such_parameter"
        );
        assert_eq!(p, Params::default(), "a refused value must not be stored");
    }

    #[test]
    fn ids_are_unique() {
        let mut ids: Vec<_> = parameters().map(|s| s.id).collect();
        ids.sort();
        let n = ids.len();
        ids.dedup();
        assert_eq!(ids.len(), n);
    }

    #[test]
    fn explicit_sigma_freezes_it() {
        let mut p = Params::default();
        p.set("sigma_long", 1e-5).unwrap();
        p.set("marr", 40e-6).unwrap();
        assert_eq!(p.get("sigma_long").unwrap(), 1e-5);
    }
}
