//! Studies: the model, the uncertain inputs and the PCE put together (what the CLI and the page run).
