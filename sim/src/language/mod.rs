//! Natural-language goals and step-by-step instructions for demonstrations, from a grammar.

mod annotation;
mod names;
mod phrases;

pub use annotation::{Annotation, LanguageStats, annotate};
pub use names::{colour_name, noun, plural};
