//! The state vector x = [z_b, ż_b, z_w, ż_w, z_r, ż_r, y, ẏ, ψ, ψ̇]
//! (docs/MODEL.md §1; vertical displacements positive downward).

/// Number of state components.
pub const DIM: usize = 10;

/// A state with named accessors, so the physics reads like the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State(pub [f64; DIM]);

impl State {
    pub fn z_b(&self) -> f64 {
        self.0[0]
    }
    pub fn dz_b(&self) -> f64 {
        self.0[1]
    }
    pub fn z_w(&self) -> f64 {
        self.0[2]
    }
    pub fn dz_w(&self) -> f64 {
        self.0[3]
    }
    pub fn z_r(&self) -> f64 {
        self.0[4]
    }
    pub fn dz_r(&self) -> f64 {
        self.0[5]
    }
    pub fn y(&self) -> f64 {
        self.0[6]
    }
    pub fn dy(&self) -> f64 {
        self.0[7]
    }
    pub fn psi(&self) -> f64 {
        self.0[8]
    }
    pub fn dpsi(&self) -> f64 {
        self.0[9]
    }
}
