//! The house table: box drawing fitted to the terminal on a terminal, ASCII when piped.

use std::io::IsTerminal;

/// An empty table in the house style: box-drawing lines fitted to the terminal's width on a
/// terminal; plain ASCII, as wide as its content, when stdout is a pipe, a file or a CI log.
pub fn new_table() -> comfy_table::Table {
    let mut t = comfy_table::Table::new();
    if std::io::stdout().is_terminal() {
        t.load_preset(comfy_table::presets::UTF8_FULL_CONDENSED);
        t.set_content_arrangement(comfy_table::ContentArrangement::Dynamic);
    } else {
        t.load_preset(comfy_table::presets::ASCII_FULL_CONDENSED);
    }
    t
}

/// An empty table in the house style with `header`.
pub fn table(header: &[&str]) -> comfy_table::Table {
    let mut t = new_table();
    t.set_header(header.iter().copied());
    t
}

pub(crate) fn short(status: &str) -> String {
    if status.chars().count() > 60 {
        status.chars().take(57).collect::<String>() + "..."
    } else {
        status.to_string()
    }
}
