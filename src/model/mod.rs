//! The deterministic wheel–rail model (SPEC.md sections 1–10).
