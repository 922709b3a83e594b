//! The networks, in candle: WalkNet (`walknet`), with the pieces they share (`layers`) and a
//! resumable Adam (`adam`).

pub mod adam;
pub mod layers;
pub mod walknet;
