//! The `--top K` summary: the K best feasible roots, by decoupling score (highest first) or by
//! Ω_TRA (lowest first). Ties go to the lower design index and root, so the list is the same
//! whatever order the chunks were merged in.

use std::cmp::Ordering;

use serde::{Deserialize, Serialize};

use crate::sweep::rows::{RootValues, Row};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RankBy {
    /// `roll_energy_fraction`, highest first.
    Score,
    /// `omega_hz`, lowest first.
    Omega,
}

/// A ranked row; a lower key ranks higher.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ranked {
    pub key: f64,
    pub row: Row,
}

impl Ranked {
    fn order(&self, other: &Ranked) -> Ordering {
        self.key
            .total_cmp(&other.key)
            .then(self.row.design.cmp(&other.row.design))
            .then(self.row.root.cmp(&other.row.root))
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TopK {
    pub k: usize,
    pub by: RankBy,
    /// Best first, at most `k`.
    pub entries: Vec<Ranked>,
    /// A key above this cannot make the sweep's list (a full list elsewhere is better): such
    /// roots are turned away before their row is built. Set on the lists of chunks only.
    #[serde(skip)]
    cutoff: Option<f64>,
}

impl TopK {
    pub fn new(k: usize, by: RankBy) -> Self {
        Self {
            k,
            by,
            entries: Vec::new(),
            cutoff: None,
        }
    }

    /// An empty list for part of the designs whose roots compete with `whole`'s: only keys
    /// that can still enter `whole` are kept.
    pub fn for_part_of(whole: &TopK) -> Self {
        let full = whole.k > 0 && whole.entries.len() == whole.k;
        Self {
            cutoff: whole.entries.last().filter(|_| full).map(|worst| worst.key),
            ..Self::new(whole.k, whole.by)
        }
    }

    /// The ranking key of a root, or `None` when it does not compete (infeasible, unscored).
    pub fn key(&self, root: &RootValues<'_>) -> Option<f64> {
        if !root.feasible() {
            return None;
        }
        match self.by {
            RankBy::Score => root.score.map(|s| -s),
            RankBy::Omega => Some(root.omega_hz()),
        }
    }

    /// Whether a row with this key and position would enter the list: checked before the row is
    /// built, so that almost every root costs one comparison.
    pub fn admits(&self, key: f64, design: u64, root: u8) -> bool {
        if self
            .cutoff
            .is_some_and(|c| key.total_cmp(&c) == Ordering::Greater)
        {
            return false;
        }
        match self.entries.last() {
            _ if self.k == 0 => false,
            Some(worst) if self.entries.len() == self.k => match key.total_cmp(&worst.key) {
                Ordering::Less => true,
                Ordering::Greater => false,
                Ordering::Equal => (design, Some(root)) < (worst.row.design, worst.row.root),
            },
            _ => true,
        }
    }

    pub fn offer(&mut self, design: u64, swept: &[f64], root: &RootValues<'_>) {
        let Some(key) = self.key(root) else {
            return;
        };
        if !self.admits(key, design, root.index) {
            return;
        }
        self.insert(Ranked {
            key,
            row: Row::from_root(design, swept, root),
        });
    }

    fn insert(&mut self, ranked: Ranked) {
        let at = self
            .entries
            .partition_point(|e| e.order(&ranked) == Ordering::Less);
        self.entries.insert(at, ranked);
        self.entries.truncate(self.k);
    }

    pub fn merge(&mut self, other: TopK) {
        for ranked in other.entries {
            if self.admits(ranked.key, ranked.row.design, ranked.row.root.unwrap_or(0)) {
                self.insert(ranked);
            }
        }
    }
}
