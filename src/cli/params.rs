//! `wheelrail params`: the parameter table.

use super::args::{ParamsArgs, TableFormat};
use super::output::write_out;
use wheelrail::error::Error;
use wheelrail::model::parameters::parameters;
use wheelrail::study::parameter_table;

pub fn run(args: &ParamsArgs) -> Result<(), Error> {
    let text = match args.format {
        TableFormat::Json => serde_json::to_string_pretty(&parameter_table()).expect("plain data serialises"),
        TableFormat::Text => text_table(),
    };
    write_out(None, &text)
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
