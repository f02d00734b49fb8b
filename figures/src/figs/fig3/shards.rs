//! Where a sweep reads and writes, and one share (`--shard I/N`) of it.

use super::*;

/// Where a sweep reads and writes.
#[derive(Debug, Clone, PartialEq)]
pub struct Paths {
    /// `data/fig3/`.
    pub data: PathBuf,
    /// The cell cache, `<data root>/cache/fig3/`.
    pub cache: PathBuf,
    /// `paper/figures/` (gets `fig3.png`, `fig3.svg`).
    pub figures: PathBuf,
}

impl Paths {
    /// The default places (honouring `PORODROP_DATA_DIR`, `PORODROP_FIGURE_DIR`).
    pub fn standard() -> Self {
        Paths {
            data: data_dir(ID),
            cache: data_root().join("cache").join(ID),
            figures: figure_dir(),
        }
    }

    /// Everything under one folder (tests): `<root>/fig3`, `<root>/cache/fig3`, `<root>/figures`.
    pub fn under(root: &Path) -> Self {
        Paths {
            data: root.join(ID),
            cache: root.join("cache").join(ID),
            figures: root.join("figures"),
        }
    }

    /// Shard file `shards/shard_I_of_N.parquet`.
    pub fn shard(&self, s: Shard) -> PathBuf {
        self.data
            .join("shards")
            .join(format!("shard_{}_of_{}.parquet", s.index, s.count))
    }
}

/// One share of the sweep ([`crate::figs::shard`]): the cells of the
/// batch groups (cells whose scenes differ only in Pe: one `(γ, resolution
/// band)` of the grid) with group index `≡ index (mod count)`, groups
/// numbered in the sorted cell order. Whole groups, so that a shard
/// simulates exactly the ensemble batches an unsharded run does and its
/// numbers are the same bytes.
pub use crate::figs::shard::Shard;

impl Shard {
    /// This share of `cells` (sorted by `(γ, Pe)`, as [`Config::cells`]).
    pub fn select(&self, cells: Vec<Cell>) -> Vec<Cell> {
        let mut keys: Vec<String> = Vec::new();
        cells
            .into_iter()
            .filter(|c| {
                let k = batch_key(&c.scene);
                let g = keys.iter().position(|x| *x == k).unwrap_or_else(|| {
                    keys.push(k);
                    keys.len() - 1
                });
                self.takes(g)
            })
            .collect()
    }
}
