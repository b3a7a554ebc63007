//! `--max-memory`: the memory a command may take before it is refused by
//! name (docs/MODEL.md §15, "Memory").

use wheelrail::error::Result;
use wheelrail::study::{parse_size, MemoryBudget};

/// The memory budget of a command: `--max-memory`, else the machine's share.
pub fn budget(max_memory: Option<&str>) -> Result<MemoryBudget> {
    match max_memory {
        Some(text) => Ok(MemoryBudget::given(parse_size("max-memory", text)?)),
        None => Ok(MemoryBudget::native_default()),
    }
}
