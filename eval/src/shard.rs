//! One machine's part of a Monte Carlo run: the items (trials of `phd sim`,
//! demonstration sets of `phd eval`) whose index is K − 1 modulo N. Every
//! item is seeded by its index alone, so a shard computes exactly the items
//! a single run would, and the shards' reports merge into that run's report
//! byte for byte.

use serde::{Deserialize, Serialize};

/// Shard K of N (`k` is K − 1): the items `index % count == k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct Shard {
    pub k: usize,
    pub count: usize,
}

/// Text that is not a shard `K/N`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BadShard(pub String);

impl std::fmt::Display for BadShard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "a shard is K/N with 1 <= K <= N, not `{}`", self.0)
    }
}

impl std::error::Error for BadShard {}

impl Shard {
    /// `K/N` with 1 <= K <= N, as on the command line.
    pub fn parse(text: &str) -> Result<Shard, BadShard> {
        let bad = || BadShard(text.to_string());
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k: k - 1, count: n })
    }

    /// Whether item `index` is this shard's.
    pub fn holds(&self, index: usize) -> bool {
        index % self.count == self.k
    }

    /// The indices below `items` that `shard` holds (all without a shard).
    pub fn indices(shard: Option<Shard>, items: usize) -> Vec<usize> {
        (0..items)
            .filter(|&i| shard.is_none_or(|s| s.holds(i)))
            .collect()
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k + 1, self.count)
    }
}

impl From<Shard> for String {
    fn from(s: Shard) -> String {
        s.to_string()
    }
}

impl TryFrom<String> for Shard {
    type Error = BadShard;
    fn try_from(text: String) -> Result<Shard, BadShard> {
        Shard::parse(&text)
    }
}

/// Why shard reports cannot be merged into one run's report.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MergeError {
    NoReports,
    /// A report is not a shard, or the shards split the run differently.
    NotShards {
        detail: String,
    },
    /// The same shard twice: its items would be counted twice.
    ShardTwice {
        shard: String,
    },
    /// A shard of the run is not among the reports.
    ShardMissing {
        shard: String,
    },
    /// A report was asked something else than the first.
    DifferentRuns {
        detail: String,
    },
    /// An item (trial or set) is in two reports.
    Duplicate {
        index: usize,
    },
    /// The shards hold fewer items than the run.
    Missing {
        found: usize,
        expected: usize,
        shards: usize,
    },
}

impl std::fmt::Display for MergeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MergeError::NoReports => write!(f, "nothing to merge"),
            MergeError::NotShards { detail } => write!(f, "not the shards of one run: {detail}"),
            MergeError::ShardTwice { shard } => {
                write!(f, "shard {shard} is given twice: it would be counted twice")
            }
            MergeError::ShardMissing { shard } => write!(f, "shard {shard} is missing"),
            MergeError::DifferentRuns { detail } => {
                write!(f, "the reports are of different runs: {detail}")
            }
            MergeError::Duplicate { index } => {
                write!(
                    f,
                    "item {index} is in two reports: it would be counted twice"
                )
            }
            MergeError::Missing {
                found,
                expected,
                shards,
            } => write!(
                f,
                "the {shards} shards hold {found} of the run's {expected} items"
            ),
        }
    }
}

impl std::error::Error for MergeError {}

/// The number N when `shards` are each of K/N exactly once for K = 1..N.
pub fn complete_shards(shards: &[Option<Shard>]) -> Result<usize, MergeError> {
    let Some(Some(first)) = shards.first() else {
        return Err(MergeError::NotShards {
            detail: "the first report is a whole run".into(),
        });
    };
    let mut seen = vec![false; first.count];
    for s in shards {
        let s = s.ok_or_else(|| MergeError::NotShards {
            detail: "a report is a whole run".into(),
        })?;
        if s.count != first.count {
            return Err(MergeError::NotShards {
                detail: format!("shard {s} beside shard {first}"),
            });
        }
        if std::mem::replace(&mut seen[s.k], true) {
            return Err(MergeError::ShardTwice {
                shard: s.to_string(),
            });
        }
    }
    match seen.iter().position(|&x| !x) {
        Some(k) => Err(MergeError::ShardMissing {
            shard: Shard {
                k,
                count: first.count,
            }
            .to_string(),
        }),
        None => Ok(first.count),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_items() {
        for n in 1..6 {
            let mut all: Vec<usize> = (1..=n)
                .flat_map(|k| Shard::indices(Some(Shard { k: k - 1, count: n }), 17))
                .collect();
            all.sort_unstable();
            assert_eq!(all, (0..17).collect::<Vec<_>>(), "{n} shards");
        }
        assert_eq!(Shard::parse("2/3"), Ok(Shard { k: 1, count: 3 }));
        assert_eq!(
            Shard::parse("2/3").map(|s| s.to_string()).as_deref(),
            Ok("2/3")
        );
        for bad in ["0/2", "3/2", "1", "a/b", "1/0"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }
}
