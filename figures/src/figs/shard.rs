//! One share (`--shard I/N`) of a target whose work is independent jobs:
//! job `j` (in the target's own fixed order) belongs to share `j mod N`.
//!
//! Fig. 3 numbers its jobs by batch group ([`super::fig3`]) and writes a
//! shard file per share, merged by `--merge N`. The `attractors` rows and
//! the `curves` each cache their result on their own (under
//! `<data root>/cache/`), so a share of them computes its jobs into the
//! cache and writes nothing else; the plain run then reads every job from
//! the cache and writes the target. On a cluster the cache must be on a file
//! system every node sees ([`docs/cluster.md`](../../../docs/cluster.md)).

use crate::error::FigError;

/// A share of a target's jobs: `index` of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// `0 <= index < count`.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Whether job `j` (in the target's fixed order) is this share's.
    pub fn takes(&self, j: usize) -> bool {
        j % self.count == self.index
    }

    /// Parse `I/N`, or `N` alone with `I` from `SLURM_ARRAY_TASK_ID`.
    pub fn parse(text: &str) -> Result<Shard, FigError> {
        let err = |m: String| FigError::Other(format!("--shard {text}: {m}"));
        let (i, n) = match text.split_once('/') {
            Some((i, n)) => (
                i.trim()
                    .parse::<usize>()
                    .map_err(|e| err(format!("index: {e}")))?,
                n.trim()
                    .parse::<usize>()
                    .map_err(|e| err(format!("count: {e}")))?,
            ),
            None => {
                let n = text
                    .trim()
                    .parse::<usize>()
                    .map_err(|e| err(format!("count: {e}")))?;
                let id = std::env::var("SLURM_ARRAY_TASK_ID")
                    .map_err(|_| err("no index given and SLURM_ARRAY_TASK_ID is not set".into()))?;
                let i = id
                    .trim()
                    .parse::<usize>()
                    .map_err(|e| err(format!("SLURM_ARRAY_TASK_ID={id}: {e}")))?;
                (i, n)
            }
        };
        if n == 0 || i >= n {
            return Err(err(format!("need 0 <= I < N, got I = {i}, N = {n}")));
        }
        Ok(Shard { index: i, count: n })
    }
}

/// The jobs of `shard` among `jobs` (in their fixed order), or all of them
/// without a shard.
pub fn share<T>(shard: Option<Shard>, jobs: Vec<T>) -> Vec<T> {
    jobs.into_iter()
        .enumerate()
        .filter(|&(j, _)| shard.is_none_or(|sh| sh.takes(j)))
        .map(|(_, job)| job)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shares of `N` partition the jobs: each job is taken by exactly one.
    #[test]
    fn the_shares_partition_the_jobs() {
        for count in 1..6 {
            for j in 0..20 {
                let takers = (0..count)
                    .filter(|&index| Shard { index, count }.takes(j))
                    .count();
                assert_eq!(takers, 1, "job {j} of {count} shares");
            }
        }
        assert_eq!(share(None, vec![1, 2, 3]), vec![1, 2, 3]);
        assert_eq!(
            share(Some(Shard { index: 1, count: 2 }), vec![1, 2, 3, 4]),
            vec![2, 4]
        );
    }
}
