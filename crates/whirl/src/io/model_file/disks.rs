//! Disks: by inertia (mass or weight, ip, it) or by geometry, placed by station or by z.

use serde::Deserialize;

use super::{Reader, S, renamed};
use crate::error::InputError;
use crate::model::DiskSpec;
use crate::units::{G0, Quantity as Q};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DiskIn {
    station: Option<S<i64>>,
    /// axial position of the station, instead of its number
    z: Option<S<f64>>,
    /// the shaft (by name) whose station at `z` is meant
    shaft: Option<S<String>>,
    mass: Option<S<f64>>,
    weight: Option<S<f64>>,
    ip: Option<S<f64>>,
    it: Option<S<f64>>,
    /// deprecated: `it`
    id: Option<S<f64>>,
    od: Option<S<f64>>,
    bore: Option<S<f64>>,
    width: Option<S<f64>>,
    material: Option<S<String>>,
}

impl Reader<'_> {
    /// A disk's station: `station = N`, or `z = …` (the station at that axial position, on the
    /// shaft named by `shaft` where several shafts have one there).
    fn disk_station(&self, d: &S<DiskIn>) -> Result<usize, InputError> {
        let r = d.get_ref();
        self.place(d.span(), "a disk", &r.station, &r.z, &r.shaft)
    }

    pub(super) fn read_disk(&mut self, d: &S<DiskIn>) -> Result<(), InputError> {
        let r = d.get_ref();
        let station = self.disk_station(d)?;
        if let Some(id) = &r.id
            && (r.od.is_some() || r.width.is_some() || r.material.is_some())
        {
            return self.err(
                id.span(),
                "a disk's `id` is its diametral (transverse) inertia, the old name of `it`, not an inner diameter; for the bore of a disk by geometry write bore = …",
            );
        }
        let it_key = renamed(self, &r.it, &r.id, "a disk's diametral inertia", "it", "id")?;
        let f = self.f();
        let geometric = r.od.is_some() || r.width.is_some() || r.material.is_some() || r.bore.is_some();
        let spec = if geometric {
            if r.mass.is_some() || r.weight.is_some() || r.ip.is_some() || it_key.is_some() {
                return self.err(d.span(), "give a disk either by geometry (od, bore, width, material) or by inertia (mass or weight, ip, it), not both");
            }
            let (Some(od), Some(w), Some(mat)) = (&r.od, &r.width, &r.material) else {
                return self.err(d.span(), "a disk by geometry needs od, width and material (bore is optional, default 0)");
            };
            let od_v = f.positive(od, "od", Q::Length)?;
            let w_v = f.positive(w, "width", Q::Length)?;
            let bore = match &r.bore {
                Some(b) => f.nonneg(b, "bore", Q::Length)?,
                None => 0.0,
            };
            if let Some(b) = r.bore.as_ref().filter(|_| bore >= od_v) {
                return self.err(b.span(), "bore must be smaller than od");
            }
            DiskSpec::by_geometry(od_v, bore, w_v, &self.material(mat)?)
        } else {
            let mass = match (&r.mass, &r.weight) {
                (Some(m), None) => f.nonneg(m, "mass", Q::Mass)?,
                (None, Some(w)) => f.nonneg(w, "weight", Q::Force)? / G0,
                (Some(m), Some(_)) => return self.err(m.span(), "give either mass or weight, not both"),
                (None, None) => 0.0,
            };
            let ip = f.opt_nonneg(&r.ip, "ip", Q::Inertia)?;
            let it = f.opt_nonneg(it_key, "it", Q::Inertia)?;
            if mass == 0.0 && ip == 0.0 && it == 0.0 {
                return self.err(d.span(), "disk has no mass, ip or it; give at least one, or geometry (od, width, material)");
            }
            if ip == 0.0 && it == 0.0 {
                let (l, _) = self.map.line_col(d.span().start);
                self.b.note(format!(
                    "{}:{l}: the disk at station {station} has a mass but no ip or it: a point mass, without rotary inertia or gyroscopic moments (give ip and it, or the disk by geometry, to include them)",
                    self.map.file.display()
                ));
            }
            DiskSpec { mass, ip, it, od: None, width: None }
        };
        let res = self.b.disk(station, spec).map(|_| ());
        self.placed(d.span(), res)
    }
}
