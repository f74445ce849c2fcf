//! Rigid transforms and the small rotation builders the constructors need.

use nalgebra::{Matrix3, Rotation3, Translation3, Unit, Vector3};

/// A rigid transform (rotation matrix and translation). Poses of frames are expressed as the
/// transform from the frame to the base frame.
pub type Pose = nalgebra::IsometryMatrix3<f64>;

/// A 3-vector in metres (positions, offsets) or unitless (axes).
pub type Vec3 = Vector3<f64>;

/// The identity transform.
pub(crate) fn identity() -> Pose {
    Pose::identity()
}

/// A pure translation.
pub(crate) fn translation(v: Vec3) -> Pose {
    Pose::from_parts(Translation3::from(v), Rotation3::identity())
}

/// Rotation about the x axis by `angle` radians.
pub(crate) fn rot_x(angle: f64) -> Pose {
    Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vec3::x_axis(), angle),
    )
}

/// Rotation about the z axis by `angle` radians.
pub(crate) fn rot_z(angle: f64) -> Pose {
    Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vec3::z_axis(), angle),
    )
}

/// The URDF `origin` transform: translation `xyz` and fixed-axis roll, pitch, yaw
/// (`R = Rz(yaw) Ry(pitch) Rx(roll)`).
pub(crate) fn from_xyz_rpy(xyz: Vec3, rpy: Vec3) -> Pose {
    Pose::from_parts(
        Translation3::from(xyz),
        Rotation3::from_euler_angles(rpy.x, rpy.y, rpy.z),
    )
}

/// A rotation whose third column is `axis`: it maps the local z axis onto `axis`. Used to bring
/// every joint into the canonical form "fixed transform, then motion along or about z".
pub(crate) fn rotation_z_to(axis: &Unit<Vec3>) -> Rotation3<f64> {
    let z = axis.into_inner();
    // Pick the base vector least aligned with z to build an orthonormal frame without cancellation.
    let helper = if z.x.abs() <= z.y.abs() && z.x.abs() <= z.z.abs() {
        Vec3::x()
    } else if z.y.abs() <= z.z.abs() {
        Vec3::y()
    } else {
        Vec3::z()
    };
    let x = helper.cross(&z).normalize();
    let y = z.cross(&x);
    Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]))
}

/// The pose `a` followed by a rotation of `angle` about its own z axis, written out so that the hot
/// path does not build a full rotation matrix (`a * Rz(angle)` with `angle`'s cosine and sine).
#[inline]
pub(crate) fn post_rot_z(a: &Pose, c: f64, s: f64) -> Pose {
    let m = a.rotation.matrix();
    let x = m.column(0);
    let y = m.column(1);
    let nx = x * c + y * s;
    let ny = y * c - x * s;
    let rot = Matrix3::from_columns(&[nx, ny, m.column(2).into_owned()]);
    Pose::from_parts(a.translation, Rotation3::from_matrix_unchecked(rot))
}

/// The pose `a` followed by a translation of `dist` along its own z axis.
#[inline]
pub(crate) fn post_trans_z(a: &Pose, dist: f64) -> Pose {
    let z = a.rotation.matrix().column(2).into_owned();
    Pose::from_parts(
        Translation3::from(a.translation.vector + z * dist),
        a.rotation,
    )
}

/// `a * b`, written as column combinations (the compiler vectorises this better than the
/// generic matrix product).
#[inline]
pub(crate) fn compose(a: &Pose, b: &Pose) -> Pose {
    let ar = a.rotation.matrix();
    let (a0, a1, a2) = (ar.column(0), ar.column(1), ar.column(2));
    let br = b.rotation.matrix();
    let col = |j: usize| a0 * br[(0, j)] + a1 * br[(1, j)] + a2 * br[(2, j)];
    let bt = &b.translation.vector;
    let t = a0 * bt.x + a1 * bt.y + a2 * bt.z + a.translation.vector;
    Pose::from_parts(
        Translation3::from(t),
        Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[col(0), col(1), col(2)])),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_z_to_is_proper_and_maps_z() {
        for v in [
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.3, -0.4, 0.5),
            Vec3::new(-1e-9, 1.0, 1e-12),
        ] {
            let axis = Unit::new_normalize(v);
            let r = rotation_z_to(&axis);
            assert!((r * Vec3::z() - axis.into_inner()).norm() < 1e-15);
            let m = r.matrix();
            assert!((m.transpose() * m - Matrix3::identity()).norm() < 1e-14);
            assert!((m.determinant() - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn post_motions_match_full_products() {
        let a = from_xyz_rpy(Vec3::new(0.1, -0.2, 0.3), Vec3::new(0.4, -0.5, 0.6));
        let q: f64 = 0.77;
        let full = a * rot_z(q);
        let fast = post_rot_z(&a, q.cos(), q.sin());
        assert!((full.to_homogeneous() - fast.to_homogeneous()).norm() < 1e-15);
        let b = from_xyz_rpy(Vec3::new(-0.7, 0.2, 0.9), Vec3::new(-1.4, 0.5, 2.6));
        assert!(((a * b).to_homogeneous() - compose(&a, &b).to_homogeneous()).norm() < 1e-15);
        let full = a * translation(Vec3::new(0.0, 0.0, q));
        let fast = post_trans_z(&a, q);
        assert!((full.to_homogeneous() - fast.to_homogeneous()).norm() < 1e-15);
    }

    #[test]
    fn rpy_matches_urdf_order() {
        // URDF: roll about x, then pitch about y, then yaw about z, all about fixed axes.
        let (r, p, y) = (0.1, 0.2, 0.3);
        let expected = Rotation3::from_axis_angle(&Vec3::z_axis(), y)
            * Rotation3::from_axis_angle(&Vec3::y_axis(), p)
            * Rotation3::from_axis_angle(&Vec3::x_axis(), r);
        let got = from_xyz_rpy(Vec3::zeros(), Vec3::new(r, p, y)).rotation;
        assert!((expected.matrix() - got.matrix()).norm() < 1e-15);
    }
}
