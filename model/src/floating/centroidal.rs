//! The centre of mass, its Jacobian, and the centroidal momentum.
//!
//! Each joint's subtree mass `mⱼ` and first moment `hⱼ = Σ mᵢ cᵢ` (base frame)
//! give the centre of mass `c = (h_b + Σ_roots hᵣ) / m` and the Jacobian's
//! columns `aⱼ × (hⱼ − mⱼ oⱼ) / m` (revolute) or `aⱼ mⱼ / m` (prismatic), for
//! the joint's axis `aⱼ` and origin `oⱼ`; the base's are `[R, −R [c]×]`.
//! The centroidal momentum is the spatial momentum `[L; K_o]` in the base
//! frame (the base rows of `M` per unit velocity) moved to the centre of
//! mass, in world axes: `h_g = [R L; R (K_o − c × L)]`.

use super::crba::base_rows;
use super::{base_inertia, placements, total_mass, FloatingData, Velocity};
use crate::algorithms::{motions_from, subspace};
use crate::model::{Error, Model};
use crate::spatial::{skew, vector, Force, Inertia, Motion};
use crate::Real;
use nalgebra::{Matrix3xX, Matrix6xX, Vector3, Vector6};

/// The centre of mass in the world at `q`.
pub fn center_of_mass<T: Real>(model: &Model, data: &mut FloatingData<T>, q: &[T]) -> Result<Vector3<T>, Error> {
    placements(model, data, q)?;
    let c = com_in_base(model, data)?;
    data.com = data.base.act_point(&c);
    Ok(data.com)
}

/// The Jacobian of the centre of mass at `q` (3 × nv, world axes).
pub fn center_of_mass_jacobian<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    q: &[T],
) -> Result<&'d Matrix3xX<T>, Error> {
    placements(model, data, q)?;
    let c = com_in_base(model, data)?;
    data.com = data.base.act_point(&c);
    let inv_mass = T::from_f64(1.0 / total_mass(model)?);
    let r = data.base.rot;
    let j = &mut data.com_jacobian;
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    j.fixed_view_mut::<3, 3>(0, 3).copy_from(&-(r * skew(&c)));
    for (i, joint) in model.joints.iter().enumerate() {
        let x = &data.joints.joint_poses[i];
        let axis = x.rot * vector::<T>(&joint.axis);
        let (m, h) = (data.subtree_mass[i], data.subtree_moment[i]);
        let column = if joint.kind.is_rotational() { axis.cross(&(h - x.trans * m)) } else { axis * m };
        j.fixed_view_mut::<3, 1>(0, 6 + i).copy_from(&(r * column * inv_mass));
    }
    Ok(&data.com_jacobian)
}

/// The centroidal momentum matrix `A_g(q)` (6 × nv; rows linear, then angular
/// momentum about the centre of mass, world axes), with `h_g = A_g v`.
pub fn centroidal_momentum_matrix<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    q: &[T],
) -> Result<&'d Matrix6xX<T>, Error> {
    base_rows(model, data, q, |d, i| {
        d.joint_poses[i].act_force(&d.composite[i].mul_motion(&subspace(&model.joints[i])))
    })?;
    let c = data.composite.first_moment * T::from_f64(1.0 / total_mass(model)?);
    data.com = data.base.act_point(&c);
    for col in 0..model.dof() + 6 {
        let m = &data.mass_matrix;
        let momentum = Force {
            lin: Vector3::new(m[(0, col)], m[(1, col)], m[(2, col)]),
            ang: Vector3::new(m[(3, col)], m[(4, col)], m[(5, col)]),
        };
        let h = to_centroidal(&data.base.rot, &c, &momentum);
        data.centroidal_matrix.set_column(col, &h);
    }
    Ok(&data.centroidal_matrix)
}

/// The centroidal momentum `h_g = [L; K_c]` at `(q, v)`, world axes:
/// `Σᵢ ᵇXᵢ* Iᵢ vᵢ + I_b v_b` moved to the centre of mass.
pub fn centroidal_momentum<T: Real>(
    model: &Model,
    data: &mut FloatingData<T>,
    q: &[T],
    v: &[T],
) -> Result<Vector6<T>, Error> {
    let (inertia, _) = placements(model, data, q)?;
    let v = Velocity::read(model, "v", v)?;
    motions_from(model, &mut data.joints, Some(&v.base), Some(v.joints), None, Motion::zero())?;
    let mut momentum = Inertia::from_f64(inertia).mul_motion(&v.base);
    let d = &data.joints;
    for (i, joint) in model.joints.iter().enumerate() {
        momentum += d.joint_poses[i].act_force(&Inertia::from_f64(&joint.inertia).mul_motion(&d.v[i]));
    }
    let c = com_in_base(model, data)?;
    data.com = data.base.act_point(&c);
    data.centroidal_momentum = to_centroidal(&data.base.rot, &c, &momentum);
    Ok(data.centroidal_momentum)
}

/// `[R L; R (K − c × L)]` of the momentum `[K; L]` about the base origin.
fn to_centroidal<T: Real>(r: &nalgebra::Matrix3<T>, c: &Vector3<T>, momentum: &Force<T>) -> Vector6<T> {
    let lin = r * momentum.lin;
    let ang = r * (momentum.ang - c.cross(&momentum.lin));
    Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
}

/// The centre of mass in the base frame (after the placements), each joint's
/// subtree mass and first moment into `data`.
pub(crate) fn com_in_base<T: Real>(model: &Model, data: &mut FloatingData<T>) -> Result<Vector3<T>, Error> {
    let base = base_inertia(model)?;
    for (i, joint) in model.joints.iter().enumerate() {
        let x = &data.joints.joint_poses[i];
        let m = T::from_f64(joint.inertia.mass);
        data.subtree_mass[i] = m;
        data.subtree_moment[i] = x.rot * vector::<T>(&joint.inertia.first_moment) + x.trans * m;
    }
    let mut h = vector::<T>(&base.first_moment);
    for i in (0..model.dof()).rev() {
        match model.joints[i].parent {
            Some(p) => {
                let (m, hi) = (data.subtree_mass[i], data.subtree_moment[i]);
                data.subtree_mass[p] += m;
                data.subtree_moment[p] += hi;
            }
            None => h += data.subtree_moment[i],
        }
    }
    Ok(h * T::from_f64(1.0 / total_mass(model)?))
}
