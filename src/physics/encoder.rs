//! The position encoder of the EHA bench: incremental, so it reads 0 where the run starts,
//! not at the stop; the cylinder's stroke is placed against it by the retracted stop's reading.

crate::element_params! {
    /// The encoder's parameters (`encoder.*`).
    pub struct EncoderParams = "encoder" {
        x_stop: "x_stop", "m", -1e-3, [-0.1, 0.0], fixed, "Reading at the retracted stop (not documented; the L5 retractions reach -0.9 mm)";
    }
}

impl EncoderParams {
    /// Cylinder extension from the retracted stop at reading x.
    #[inline]
    pub fn extension(&self, x: f64) -> f64 {
        x - self.x_stop
    }
}
