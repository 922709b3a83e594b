//! What can go wrong loading a network, said in terms of its files.

/// A network that could not be loaded: its card, its checkpoint or its weights.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// A card or a checkpoint's `state.json` that does not read (the file and why).
    #[error("{file}: {message}")]
    File { file: String, message: String },
    /// A tensor the network ships with is not in its weights.
    #[error("no `{0}` in the weights")]
    Missing(String),
    /// A tensor the network ships with has the wrong size.
    #[error("`{0}` in the weights has the wrong size")]
    WrongSize(String),
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The weights themselves (candle's safetensors reader, or a shape that does not fit the
    /// config).
    #[error("{0}")]
    Net(#[from] candle_core::Error),
}
