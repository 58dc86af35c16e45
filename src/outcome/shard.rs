//! A deterministic share of a run's paths, for running one job as N
//! processes side by side (a Slurm job array, a Kubernetes indexed Job):
//! shard K of N takes the paths whose id hashes to K - 1 modulo N, the same
//! share whatever the machine, the order of the layer or the thread count.

use std::fmt;

/// Shard `k` (1-based) of `n`, written "K/N" with 1 <= K <= N.
///
/// ```
/// use runout::outcome::shard::Shard;
/// assert_eq!("2/3".parse::<Shard>(), Ok(Shard { k: 2, n: 3 }));
/// assert!("0/3".parse::<Shard>().is_err() && "4/3".parse::<Shard>().is_err() && "x".parse::<Shard>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub k: u64,
    pub n: u64,
}

impl Shard {
    /// Is the path with this id in the shard?
    pub fn contains(&self, id: &str) -> bool {
        crate::outcome::stable_hash(id) % self.n == self.k - 1
    }
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("--shard {s}: give K/N, the K-th of N shards, 1 <= K <= N (e.g. 1/8)");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (u64, u64) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every id is in exactly one shard, and the shares are about even.
    #[test]
    fn shards_partition_the_ids() {
        let n = 4;
        let shards: Vec<Shard> = (1..=n).map(|k| Shard { k, n }).collect();
        let mut sizes = vec![0usize; n as usize];
        for i in 0..4000 {
            let id = format!("path-{i}");
            let owners: Vec<usize> = (0..shards.len()).filter(|&s| shards[s].contains(&id)).collect();
            assert_eq!(owners.len(), 1, "{id}");
            sizes[owners[0]] += 1;
        }
        assert!(sizes.iter().all(|&s| (900..=1100).contains(&s)), "{sizes:?}");
        // FNV-1a's published value for "a".
        assert_eq!(crate::outcome::stable_hash("a"), 0xaf63_dc4c_8601_ec8c);
    }
}
