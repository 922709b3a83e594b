//! The networks, in candle: WalkNet (`walknet`) and the pose prior (`prior`), with the pieces
//! they share (`layers`, differentiable `rotation`s and forward kinematics `fk`) and a
//! resumable Adam (`adam`).

pub mod adam;
pub mod fk;
pub mod layers;
pub mod prior;
pub mod rotation;
pub mod transnet;
pub mod walknet;
