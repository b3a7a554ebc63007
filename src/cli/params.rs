//! `wheelrail params`: the parameter table.

use super::args::{ParamsArgs, TableFormat};
use super::output::print;
use wheelrail::error::Error;
use wheelrail::model::parameters::parameters;
use wheelrail::study::parameter_table;

pub fn run(args: &ParamsArgs) -> Result<(), Error> {
    let text = match args.format {
        TableFormat::Json => serde_json::to_string_pretty(&parameter_table()).expect("plain data serialises"),
        TableFormat::Text => text_table(),
        TableFormat::Markdown => markdown_table(),
    };
    print(&text)
}

fn text_table() -> String {
    let mut s = format!(
        "{:<18} {:<10} {:<10} {:>12} {:>24}  {}\n",
        "id", "symbol", "unit", "default", "range", "meaning"
    );
    for p in parameters() {
        let default = p.default.map_or("derived".to_string(), |d| format!("{d}"));
        let range = format!("[{}, {}]", p.min, p.max);
        s += &format!(
            "{:<18} {:<10} {:<10} {:>12} {:>24}  {}\n",
            p.id, p.symbol, p.unit, default, range, p.meaning
        );
    }
    s
}

/// The table of docs/MODEL.md §2, pasted there between marker comments
/// (tests/integration/docs.rs fails when the two differ).
fn markdown_table() -> String {
    let mut s =
        String::from("| id | symbol | unit | default | range | meaning |\n|---|---|---|---|---|---|\n");
    let cell = |text: &str| text.replace('|', "\\|");
    for p in parameters() {
        let default = p.default.map_or("derived".to_string(), number);
        s += &format!(
            "| `{}` | {} | {} | {} | [{}, {}] | {} |\n",
            p.id,
            cell(p.symbol),
            if p.unit.is_empty() {
                "–".to_string()
            } else {
                cell(p.unit)
            },
            default,
            number(p.min),
            number(p.max),
            cell(p.meaning)
        );
    }
    s
}

/// 2.1e11 rather than 210000000000: readable in a document.
fn number(x: f64) -> String {
    if x != 0.0 && !(1e-3..1e5).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}
