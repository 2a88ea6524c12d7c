//! Grid points and shards.

use serde_yaml::Value;

/// One run of a sweep: its index in the grid, the swept values, the seed and the scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPoint {
    /// Position in the grid (values vary in file order, the first slowest; seeds fastest).
    pub index: usize,
    /// The value of each swept field.
    pub values: Vec<Value>,
    /// The run's seed.
    pub seed: u64,
    /// The resolved scenario as YAML.
    pub scenario_yaml: String,
}

/// The cartesian product of the axes, first axis slowest.
pub fn cartesian(axes: &[Vec<Value>]) -> Vec<Vec<Value>> {
    let mut out = vec![Vec::new()];
    for axis in axes {
        out = out
            .into_iter()
            .flat_map(|prefix| {
                axis.iter().map(move |v| {
                    let mut p = prefix.clone();
                    p.push(v.clone());
                    p
                })
            })
            .collect();
    }
    out
}

/// A deterministic share of a grid: run `index` belongs to shard `index mod count`, so every
/// shard gets a similar mix of cheap and expensive runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 0-based.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole grid.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `i/n` (0 <= i < n).
    pub fn parse(text: &str) -> Result<Shard, String> {
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| format!("expected I/N, got `{text}`"))?;
        let index: usize = i.trim().parse().map_err(|e| format!("`{i}`: {e}"))?;
        let count: usize = n.trim().parse().map_err(|e| format!("`{n}`: {e}"))?;
        if count == 0 || index >= count {
            return Err(format!("shard {index}/{count}: need 0 <= I < N"));
        }
        Ok(Shard { index, count })
    }

    /// Whether run `index` is in this shard.
    pub fn contains(&self, index: usize) -> bool {
        index % self.count == self.index
    }
}
