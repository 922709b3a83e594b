//! The networks, in candle: WalkNet (`walknet`), TransNet (`transnet`) and the pose prior
//! (`prior`), with the pieces they share (`layers`, differentiable `rotation`s and forward
//! kinematics `fk`), a resumable Adam (`adam`), weights drawn from a seed (`seeded`) and the
//! form they ship in (`card`), one loader for all three (`loader`) and its error (`error`).

pub mod adam;
pub mod card;
pub mod error;
pub mod fk;
pub mod layers;
pub mod loader;
pub mod prior;
pub mod rotation;
pub mod seeded;
pub mod transnet;
pub mod walknet;
