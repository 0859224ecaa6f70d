//! MyPaint event files (libmypaint tests/events): one row per motion event,
//! `time_s x y pressure`, whitespace separated. x and y are canvas pixels, taken at
//! [`DEFAULT_DPI`]; y points down. Pressure 0 rows are the pen hovering between strokes. Blank
//! lines and lines starting with `#` are skipped.

use super::{default_sample, utf8, Budget, RawRecording, RawStroke, DEFAULT_DPI, MM_PER_IN};
use crate::error::{BristleError, Result};

pub(crate) fn read(bytes: &[u8], budget: &mut Budget) -> Result<RawRecording> {
    let text = utf8(bytes)?;
    let mm_per_px = MM_PER_IN / DEFAULT_DPI;
    // One timeline for the whole file: hover rows still count for time order, so the stroke
    // splitting in `finish` sees them as pressure 0 samples of a single raw stroke.
    let mut stroke = RawStroke::new("line 1");
    stroke.has_time = true;
    stroke.has_pressure = true;
    let mut last_t = f64::NEG_INFINITY;
    for (index, line) in text.lines().enumerate() {
        let place = format!("line {}", index + 1);
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.len() != 4 {
            return Err(BristleError::input(format!(
                "expected 4 numbers `time x y pressure`, found {} fields",
                fields.len()
            ))
            .at(place));
        }
        let mut v = [0.0; 4];
        for (slot, (field, what)) in
            v.iter_mut().zip(fields.iter().zip(["time", "x", "y", "pressure"]))
        {
            let value: f64 = field.parse().map_err(|_| {
                BristleError::input(format!("{what} `{field}` is not a number")).at(place.clone())
            })?;
            if !value.is_finite() {
                return Err(BristleError::input(format!("{what} is {value}, not a finite number"))
                    .at(place));
            }
            *slot = value;
        }
        let [t, x, y, pressure] = v;
        if t < 0.0 {
            return Err(BristleError::input(format!("negative time {t} s")).at(place));
        }
        if t < last_t {
            return Err(BristleError::input(format!(
                "time runs backwards ({t} s after {last_t} s)"
            ))
            .at(place));
        }
        last_t = t;
        if !(0.0..=1.0).contains(&pressure) {
            return Err(
                BristleError::input(format!("pressure {pressure} is outside 0..1")).at(place)
            );
        }
        budget.samples(1).map_err(|e| e.at(place.clone()))?;
        let mut s = default_sample(x * mm_per_px, y * mm_per_px);
        s.t_s = t;
        s.pressure = pressure;
        stroke.samples.push(s);
        stroke.sample_places.push(place);
    }
    Ok(RawRecording { strokes: vec![stroke], document_size_mm: None })
}

#[cfg(test)]
mod tests {
    use super::super::{read_recording, InputFormat};

    #[test]
    fn rows_become_strokes_split_by_hover() {
        let data = b"0 0 0 0\n0.01 96 0 0.5\n0.02 192 0 0.25\n0.03 0 0 0\n# c\n\n0.04 0 96 1\n";
        let rec = read_recording(data, "t.dat", None).unwrap();
        assert_eq!(rec.format, InputFormat::Mypaint);
        assert_eq!(rec.strokes.len(), 2);
        let s = &rec.strokes[0].samples;
        assert_eq!(s.len(), 2);
        assert!((s[0].x_mm - 25.4).abs() < 1e-12 && (s[1].x_mm - 50.8).abs() < 1e-12);
        assert_eq!((s[0].t_s, s[0].pressure), (0.01, 0.5));
        assert!((rec.strokes[1].samples[0].y_mm - 25.4).abs() < 1e-12);
        assert!(rec.channels.time && rec.channels.pressure && !rec.channels.tilt);
    }

    #[test]
    fn bad_rows_name_their_line() {
        let err = read_recording(b"0 0 0 0\n0.1 1 2\n", "t.dat", None).unwrap_err();
        assert_eq!(
            err.to_string(),
            "t.dat: line 2: expected 4 numbers `time x y pressure`, found 3 fields"
        );
        let err = read_recording(b"0 0 0 0\n0.1 1 NaN 0.5\n", "t.dat", None).unwrap_err();
        assert_eq!(err.to_string(), "t.dat: line 2: y is NaN, not a finite number");
        let err = read_recording(b"0.2 0 0 0\n0.1 1 1 0.5\n", "t.dat", None).unwrap_err();
        assert_eq!(err.to_string(), "t.dat: line 2: time runs backwards (0.1 s after 0.2 s)");
    }
}
