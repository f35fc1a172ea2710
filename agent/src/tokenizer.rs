//! Lower-cased words and punctuation marks, and a vocabulary built from the training split.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Index of the padding token.
pub const PAD: usize = 0;
/// Index of the unknown-word token.
pub const UNK: usize = 1;

/// A vocabulary: words seen at least `min_count` times in training, then `<pad>` and `<unk>`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tokenizer {
    /// Index → word; 0 is `<pad>`, 1 is `<unk>`.
    pub words: Vec<String>,
    #[serde(skip)]
    index: BTreeMap<String, usize>,
}

/// Splits text into lower-cased words and single punctuation marks.
pub fn split(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    for c in text.chars() {
        if c.is_alphanumeric() || c == '\'' {
            word.extend(c.to_lowercase());
        } else {
            if !word.is_empty() {
                out.push(std::mem::take(&mut word));
            }
            if !c.is_whitespace() {
                out.push(c.to_string());
            }
        }
    }
    if !word.is_empty() {
        out.push(word);
    }
    out
}

impl Tokenizer {
    /// Builds the vocabulary of `texts`, keeping words seen at least `min_count` times, most
    /// frequent first (ties alphabetically).
    pub fn build<'a>(texts: impl IntoIterator<Item = &'a str>, min_count: usize) -> Tokenizer {
        let mut counts: BTreeMap<String, usize> = BTreeMap::new();
        for t in texts {
            for w in split(t) {
                *counts.entry(w).or_default() += 1;
            }
        }
        let mut kept: Vec<(String, usize)> = counts
            .into_iter()
            .filter(|(_, n)| *n >= min_count)
            .collect();
        kept.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        let words = ["<pad>".to_string(), "<unk>".to_string()]
            .into_iter()
            .chain(kept.into_iter().map(|(w, _)| w))
            .collect();
        Tokenizer::from_words(words)
    }

    /// A tokenizer over a saved word list.
    pub fn from_words(words: Vec<String>) -> Tokenizer {
        let index = words
            .iter()
            .enumerate()
            .map(|(i, w)| (w.clone(), i))
            .collect();
        Tokenizer { words, index }
    }

    /// Token indices of `text`; unknown words become [`UNK`]. Never empty (an empty text is one `<unk>`).
    pub fn encode(&self, text: &str) -> Vec<usize> {
        let ids: Vec<usize> = split(text)
            .iter()
            .map(|w| self.index.get(w).copied().unwrap_or(UNK))
            .collect();
        if ids.is_empty() { vec![UNK] } else { ids }
    }

    /// The words of `ids`.
    pub fn decode(&self, ids: &[usize]) -> Vec<&str> {
        ids.iter()
            .map(|&i| self.words.get(i).map(String::as_str).unwrap_or("<unk>"))
            .collect()
    }

    /// Vocabulary size, special tokens included.
    pub fn len(&self) -> usize {
        self.words.len()
    }

    /// Whether only the special tokens are known.
    pub fn is_empty(&self) -> bool {
        self.words.len() <= 2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_round_trips_through_the_vocabulary_and_unknown_words_map_to_unk() {
        let t = Tokenizer::build(
            ["Turn left, then walk to the fridge.", "Open the fridge."],
            1,
        );
        let ids = t.encode("Open the fridge, then turn left.");
        assert_eq!(
            t.decode(&ids).join(" "),
            "open the fridge , then turn left ."
        );
        assert_eq!(
            t.encode("Grab the zebra"),
            vec![UNK, t.encode("the")[0], UNK]
        );
        let saved = serde_json::to_string(&t.words).unwrap();
        assert_eq!(
            Tokenizer::from_words(serde_json::from_str(&saved).unwrap()),
            t
        );
    }
}
