//! Our own JSON recording format (schema in docs/INPUT.md):
//! `{"version": 1, "units": "mm"|"px"|"in", "dpi": 96, "document_size": [w, h],
//!   "strokes": [{"samples": [{"t", "x", "y", "pressure", "tilt_x", "tilt_y" | "altitude",
//!   "azimuth", "twist"}]}]}`; angles in degrees, time in seconds. Unknown keys are errors so
//! typos do not silently become defaults.

use serde::Deserialize;

use super::{
    default_sample, over_limit, Budget, RawRecording, RawStroke, Tilt, DEFAULT_DPI, MM_PER_IN,
};
use crate::error::{BristleError, Result};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    #[serde(default)]
    version: Option<u32>,
    #[serde(default)]
    units: Option<String>,
    #[serde(default)]
    dpi: Option<f64>,
    #[serde(default)]
    document_size: Option<[f64; 2]>,
    strokes: Vec<JsonStroke>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonStroke {
    samples: Vec<JsonSample>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonSample {
    t: Option<f64>,
    x: f64,
    y: f64,
    pressure: Option<f64>,
    tilt_x: Option<f64>,
    tilt_y: Option<f64>,
    altitude: Option<f64>,
    azimuth: Option<f64>,
    twist: Option<f64>,
}

impl JsonSample {
    /// Which optional channels this sample carries: time, pressure, tilt, twist.
    fn channels(&self) -> [bool; 4] {
        let tilt = self.tilt_x.is_some()
            || self.tilt_y.is_some()
            || self.altitude.is_some()
            || self.azimuth.is_some();
        [self.t.is_some(), self.pressure.is_some(), tilt, self.twist.is_some()]
    }

    fn tilt(&self) -> std::result::Result<Option<Tilt>, &'static str> {
        match (self.tilt_x, self.tilt_y, self.altitude, self.azimuth) {
            (None, None, None, None) => Ok(None),
            (Some(tx), Some(ty), None, None) => {
                Ok(Some(Tilt::from_plane_angles(tx.to_radians(), ty.to_radians())))
            }
            (None, None, Some(alt), Some(az)) => {
                if !(0.0..=90.0).contains(&alt) {
                    return Err("altitude must be 0..90 degrees");
                }
                Ok(Some(Tilt { altitude_rad: alt.to_radians(), azimuth_rad: az.to_radians() }))
            }
            _ => Err("give tilt as both tilt_x and tilt_y, or both altitude and azimuth"),
        }
    }
}

pub(crate) fn read(bytes: &[u8], budget: &mut Budget) -> Result<RawRecording> {
    // serde builds every sample before we see one: bound them first. Every sample and every
    // stroke is a JSON object, and the format has no other objects but the file (nor strings
    // that could hold braces but its units), so the braces bound the samples and strokes.
    let objects = bytes.iter().filter(|&&b| b == b'{').count();
    let allowed =
        budget.limits.max_samples.saturating_add(budget.limits.max_strokes).saturating_add(1);
    if objects > allowed {
        return Err(over_limit(
            objects,
            "JSON objects",
            format!("{allowed} (samples, strokes and the file)"),
        ));
    }
    let file: File =
        serde_json::from_slice(bytes).map_err(|e| super::jsonish::syntax_error(&e, "recording"))?;
    if let Some(v) = file.version {
        if v != 1 {
            return Err(BristleError::input(format!("unsupported version {v} (known: 1)")));
        }
    }
    // (numerator, denominator) of mm per unit, so that e.g. 254 px at 254 dpi is exactly 25.4 mm.
    let (num, den) = match file.units.as_deref().unwrap_or("mm") {
        "mm" => (1.0, 1.0),
        "in" => (MM_PER_IN, 1.0),
        "px" => {
            let dpi = file.dpi.unwrap_or(DEFAULT_DPI);
            if !(dpi.is_finite() && dpi > 0.0) {
                return Err(BristleError::input(format!("dpi must be positive, not {dpi}")));
            }
            (MM_PER_IN, dpi)
        }
        other => {
            return Err(BristleError::input(format!("unknown units `{other}` (known: mm, px, in)")))
        }
    };
    if file.dpi.is_some() && file.units.as_deref() != Some("px") {
        return Err(BristleError::input("dpi is only meaningful with \"units\": \"px\""));
    }
    let to_mm = |v: f64| v * num / den;
    let mut out = RawRecording {
        strokes: Vec::with_capacity(file.strokes.len()),
        document_size_mm: file.document_size.map(|[w, h]| [to_mm(w), to_mm(h)]),
    };
    for (si, js) in file.strokes.iter().enumerate() {
        let mut stroke = RawStroke::new(format!("stroke {}", si + 1));
        let first = js.samples.first().map(JsonSample::channels).unwrap_or_default();
        [stroke.has_time, stroke.has_pressure, stroke.has_tilt, stroke.has_twist] = first;
        for (i, j) in js.samples.iter().enumerate() {
            let place = || format!("stroke {}, sample {}", si + 1, i + 1);
            if j.channels() != first {
                return Err(BristleError::input(
                    "every sample of a stroke must give the same channels (t, pressure, tilt, \
                     twist) as its first sample",
                )
                .at(place()));
            }
            let mut s = default_sample(to_mm(j.x), to_mm(j.y));
            if let Some(t) = j.t {
                s.t_s = t;
            }
            if let Some(p) = j.pressure {
                s.pressure = p;
            }
            if let Some(tilt) = j.tilt().map_err(|m| BristleError::input(m).at(place()))? {
                s.tilt = tilt;
            }
            if let Some(tw) = j.twist {
                s.twist_rad = tw.to_radians();
            }
            stroke.samples.push(s);
        }
        out.strokes.push(stroke);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::read_recording;

    #[test]
    fn units_and_channels() {
        let data = br#"{"units": "px", "dpi": 254, "document_size": [1000, 500],
            "strokes": [{"samples": [
                {"t": 0, "x": 10, "y": 20, "pressure": 0.25, "altitude": 60, "azimuth": 90},
                {"t": 0.5, "x": 20, "y": 20, "pressure": 0.5, "altitude": 45, "azimuth": 0}]}]}"#;
        let rec = read_recording(data, "r.json", None).unwrap();
        assert_eq!(rec.document_size_mm, Some([100.0, 50.0]));
        let s = &rec.strokes[0].samples;
        assert_eq!((s[0].x_mm, s[0].y_mm, s[1].t_s, s[0].pressure), (1.0, 2.0, 0.5, 0.25));
        assert!((s[0].tilt.altitude_rad - 60f64.to_radians()).abs() < 1e-12);
        assert!(rec.channels.time && rec.channels.pressure && rec.channels.tilt);
        assert!(!rec.channels.twist);
    }

    #[test]
    fn errors_name_line_or_sample() {
        let err = read_recording(b"{\"strokes\": [\n{\"samples\": [{\"x\": 1}]}]}", "r.json", None)
            .unwrap_err();
        assert!(err.to_string().starts_with("r.json: line 2, column "), "{err}");
        let data = br#"{"strokes": [{"samples": [{"x": 1, "y": 1, "t": 0}, {"x": 2, "y": 1}]}]}"#;
        let err = read_recording(data, "r.json", None).unwrap_err();
        assert!(err.to_string().starts_with("r.json: stroke 1, sample 2: every sample"), "{err}");
    }
}
