//! `paper`: the seed paper's study redone, side by side with its numbers, with plots and an
//! honest report of where its numbers cannot be reproduced.
pub mod data;
pub mod erratum;
pub mod html;
pub mod region;
pub mod sine;
