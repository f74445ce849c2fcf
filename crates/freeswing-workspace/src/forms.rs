//! How the volume's values are written in documents where the field-by-field form is not the
//! right one (feature `serde`): a limit policy as `ignore_limits`, a shard as `[I, N]` (checked
//! when read), a fill's records as four columns of one length (checked when read).

use crate::fill::Record;
use crate::label::Label;
use crate::shard::Shard;
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A [`freeswing_model::LimitPolicy`] as the boolean `ignore_limits`.
pub(crate) mod ignore_limits {
    use super::*;
    use freeswing_model::LimitPolicy;

    pub(crate) fn serialize<S: Serializer>(p: &LimitPolicy, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_bool(*p == LimitPolicy::Ignore)
    }
    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<LimitPolicy, D::Error> {
        Ok(if bool::deserialize(d)? {
            LimitPolicy::Ignore
        } else {
            LimitPolicy::Respect
        })
    }
}

impl Serialize for Shard {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        [self.index(), self.count()].serialize(s)
    }
}

impl<'de> Deserialize<'de> for Shard {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Shard, D::Error> {
        let [index, count] = <[usize; 2]>::deserialize(d)?;
        Shard::new(index, count).map_err(D::Error::custom)
    }
}

/// One round's records as columns.
#[derive(Serialize, Deserialize)]
struct Columns {
    cells: Vec<usize>,
    labels: Vec<u8>,
    samples: Vec<u64>,
    rests: Vec<u32>,
}

/// A fill's records, per round, as [`Columns`].
pub(crate) mod record_columns {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(
        rounds: &[Vec<Record>],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        let columns: Vec<Columns> = rounds
            .iter()
            .map(|records| Columns {
                cells: records.iter().map(|r| r.cell).collect(),
                labels: records.iter().map(|r| r.label as u8).collect(),
                samples: records.iter().map(|r| r.sample).collect(),
                rests: records.iter().map(|r| r.rest).collect(),
            })
            .collect();
        columns.serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Vec<Vec<Record>>, D::Error> {
        let columns = Vec::<Columns>::deserialize(d)?;
        columns
            .into_iter()
            .enumerate()
            .map(|(round, c)| {
                let n = c.cells.len();
                if c.labels.len() != n || c.samples.len() != n || c.rests.len() != n {
                    return Err(D::Error::custom(format!(
                        "round {}: the cells, labels, samples and rests differ in length",
                        round + 1
                    )));
                }
                (0..n)
                    .map(|i| {
                        let label = Label::from_byte(c.labels[i]);
                        if label == Label::Unreachable || label as u8 != c.labels[i] {
                            return Err(D::Error::custom(format!(
                                "round {}: label {} is not 1, 2 or 3",
                                round + 1,
                                c.labels[i]
                            )));
                        }
                        Ok(Record {
                            cell: c.cells[i],
                            label,
                            sample: c.samples[i],
                            rest: c.rests[i],
                        })
                    })
                    .collect()
            })
            .collect()
    }
}
