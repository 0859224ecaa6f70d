//! `bristle brushes`: lists the presets (text or `--json`), or prints one preset's JSON with
//! `--save NAME` so it can be edited and passed back with `--brush FILE.json`.

use bristle::brush::{preset, Brush, PRESET_DESCRIPTIONS};
use bristle::error::{BristleError, Result};
use serde::Serialize;

use super::brush_args::load_brush;
use super::io::{print_out, write_atomic, write_json};

#[derive(clap::Args)]
pub struct BrushesArgs {
    /// Print the list as JSON (an array of full brush parameter objects).
    #[arg(long)]
    pub json: bool,
    /// Print the JSON of this preset (or brush file), ready to edit and pass to `--brush`.
    #[arg(long, value_name = "PRESET|FILE.json")]
    pub save: Option<String>,
    /// With --save: write to this file instead of standard output.
    #[arg(long, short, value_name = "FILE.json", requires = "save")]
    pub out: Option<String>,
}

#[derive(Serialize)]
struct Listed {
    description: &'static str,
    bristle_diameter_mm: f64,
    #[serde(flatten)]
    params: bristle::brush::BrushParams,
}

pub fn run(args: BrushesArgs) -> Result<i32> {
    if let Some(name) = &args.save {
        let params = load_brush(name)?;
        Brush::build(&params).map_err(|e| e.in_file(name))?;
        let text = serde_json::to_string_pretty(&params)
            .map_err(|e| BristleError::internal(format!("cannot serialize JSON: {e}")))?;
        let text = format!("{}\n", collapse_number_arrays(&text));
        write_atomic(args.out.as_deref().unwrap_or("-"), text.as_bytes())?;
        return Ok(0);
    }
    let mut listed = Vec::new();
    for (name, description) in PRESET_DESCRIPTIONS {
        let params = preset(name)
            .ok_or_else(|| BristleError::internal(format!("preset {name} is missing")))?;
        let brush = Brush::build(&params)?;
        listed.push(Listed {
            description,
            bristle_diameter_mm: brush.max_bristle_diameter_mm(),
            params,
        });
    }
    if args.json {
        write_json("-", &listed)?;
        return Ok(0);
    }
    let mut text = format!(
        "{:<12} {:>7} {:>9} {:>8} {:>9}  description\n",
        "preset", "size", "length", "bristles", "stiffness"
    );
    for l in &listed {
        let p = &l.params;
        text += &format!(
            "{:<12} {:>4} mm {:>6} mm {:>8} {:>9}  {}\n",
            p.name, p.size_mm, p.length_mm, p.bristles, p.stiffness, l.description
        );
    }
    text += "\nSave one as JSON to edit: bristle brushes --save round-point > my.json; use it with --brush my.json\n";
    print_out(text.as_bytes())?;
    Ok(0)
}

/// Puts every innermost array (numbers only) of pretty JSON on one line, so points read as
/// `[0.35, 0.82]` rather than four lines each.
fn collapse_number_arrays(pretty: &str) -> String {
    let mut out = String::with_capacity(pretty.len());
    let mut rest = pretty;
    while let Some(open) = rest.find('[') {
        out.push_str(&rest[..=open]);
        rest = &rest[open + 1..];
        let Some(close) = rest.find(']') else { break };
        let inner = &rest[..close];
        if inner.contains(['[', '{', '"']) {
            continue;
        }
        let items: Vec<&str> = inner.split(',').map(str::trim).filter(|t| !t.is_empty()).collect();
        out.push_str(&items.join(", "));
        out.push(']');
        rest = &rest[close + 1..];
    }
    out.push_str(rest);
    out
}
