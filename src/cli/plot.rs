//! Charts shared by `psmodel flight --plot` and `psmodel envelope` (SVG, no system
//! libraries).

use psmodel::trajectory::{PointOutput, Summary};

/// The series the profile chart needs (one entry per integrated point).
#[derive(Default)]
pub struct ProfileSeries {
    pub points: Vec<(f64, f64, f64, f64, f64, f64, psmodel::trajectory::Phase)>,
}

impl ProfileSeries {
    pub fn push(&mut self, o: &PointOutput) {
        let _ = o;
    }
}

pub fn draw_profile(path: &std::path::Path, series: &ProfileSeries, summary: &Summary) -> Result<(), String> {
    let _ = (path, series, summary);
    Err("plot not built yet".into())
}
