//! Materials and section properties of the example airframe (SI).
//!
//! Values are representative of a medium helicopter's light-alloy semi-monocoque, not of a
//! particular aircraft. Bars follow the NASTRAN CBAR convention: element $x$ from end A to
//! end B, plane 1 spanned by $x$ and the orientation vector $v$, $I_1$ resisting bending in
//! plane 1 and $I_2$ in plane 2; no shear flexibility (K1, K2 blank). The mass per length of
//! a bar is $\rho A$ (PBAR) or $\rho \pi (R_o^2 - R_i^2)$ (PBARL TUBE); of a shell
//! $\rho t + m_{ns}$; of a rod $\rho A$.

/// An isotropic material (MAT1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Material {
    pub mid: u32,
    pub young_pa: f64,
    pub poisson_nd: f64,
    pub density_kg_per_m3: f64,
}

/// 2024/7075-like aluminium.
pub(crate) const ALUMINIUM: Material =
    Material { mid: 1, young_pa: 71.0e9, poisson_nd: 0.33, density_kg_per_m3: 2800.0 };
/// Steel (struts, mast).
pub(crate) const STEEL: Material = Material { mid: 2, young_pa: 210.0e9, poisson_nd: 0.30, density_kg_per_m3: 7850.0 };

/// A PSHELL: membrane and bending material `material`, transverse shear by the same.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Shell {
    pub pid: u32,
    pub name: &'static str,
    pub thickness_m: f64,
    /// 12 I / T^3 (1 for a solid plate; larger for a sandwich).
    pub bending_ratio_nd: f64,
    pub nsm_kg_per_m2: f64,
    pub material: Material,
}

/// Cabin and nose skin, 1.2 mm.
pub(crate) const CABIN_SKIN: Shell = Shell {
    pid: 1,
    name: "cabin skin",
    thickness_m: 1.2e-3,
    bending_ratio_nd: 1.0,
    nsm_kg_per_m2: 0.0,
    material: ALUMINIUM,
};
/// Tail-boom skin, 1.2 mm (a separate PID so it can be changed alone).
pub(crate) const BOOM_SKIN: Shell = Shell {
    pid: 2,
    name: "boom skin",
    thickness_m: 1.2e-3,
    bending_ratio_nd: 1.0,
    nsm_kg_per_m2: 0.0,
    material: ALUMINIUM,
};
/// Cabin floor: sandwich of two 1 mm faces on a 20 mm core (I = 2.2e-7 m^4/m), core mass as NSM.
pub(crate) const FLOOR: Shell = Shell {
    pid: 3,
    name: "floor sandwich",
    thickness_m: 2.0e-3,
    bending_ratio_nd: 330.0,
    nsm_kg_per_m2: 1.0,
    material: ALUMINIUM,
};

/// A PBAR (area and inertias given directly).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bar {
    pub pid: u32,
    pub name: &'static str,
    pub area_m2: f64,
    pub i1_m4: f64,
    pub i2_m4: f64,
    pub torsion_m4: f64,
    pub material: Material,
}

/// Cabin frames (v along the fuselage axis, so I2 is the in-plane frame bending): an 80 mm Z.
pub(crate) const FRAME: Bar = Bar {
    pid: 11,
    name: "frame",
    area_m2: 2.1e-4,
    i1_m4: 1.0e-8,
    i2_m4: 3.0e-7,
    torsion_m4: 2.0e-10,
    material: ALUMINIUM,
};
/// Main frames: gearbox-strut frames (x = 2.5, 3.5 m), aft cabin frame (5.0 m), boom joint (6.5 m).
pub(crate) const MAIN_FRAME: Bar = Bar {
    pid: 12,
    name: "main frame",
    area_m2: 4.0e-4,
    i1_m4: 4.0e-8,
    i2_m4: 1.2e-6,
    torsion_m4: 1.0e-9,
    material: ALUMINIUM,
};
/// Boom frames.
pub(crate) const BOOM_FRAME: Bar = Bar {
    pid: 13,
    name: "boom frame",
    area_m2: 1.0e-4,
    i1_m4: 3.0e-9,
    i2_m4: 6.0e-8,
    torsion_m4: 1.0e-10,
    material: ALUMINIUM,
};
/// Cabin stringers (v radial, so I1 is the bending normal to the skin): a 25 mm hat.
pub(crate) const STRINGER: Bar = Bar {
    pid: 14,
    name: "stringer",
    area_m2: 1.0e-4,
    i1_m4: 1.0e-8,
    i2_m4: 5.0e-9,
    torsion_m4: 2.0e-9,
    material: ALUMINIUM,
};
/// Boom longerons (the stringers every 30° that run aft of the boom joint).
pub(crate) const LONGERON: Bar = Bar {
    pid: 15,
    name: "boom longeron",
    area_m2: 2.5e-4,
    i1_m4: 3.0e-8,
    i2_m4: 1.5e-8,
    torsion_m4: 5.0e-9,
    material: ALUMINIUM,
};
/// Transverse floor beams at the cabin frames (v vertical, so I1 is the vertical bending): a 100 mm I.
pub(crate) const FLOOR_BEAM: Bar = Bar {
    pid: 16,
    name: "floor beam",
    area_m2: 4.0e-4,
    i1_m4: 1.2e-6,
    i2_m4: 5.0e-8,
    torsion_m4: 3.0e-10,
    material: ALUMINIUM,
};

/// A PBARL TUBE (outer and inner radius).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tube {
    pub pid: u32,
    pub name: &'static str,
    pub outer_radius_m: f64,
    pub inner_radius_m: f64,
    pub material: Material,
}

impl Tube {
    pub(crate) fn area_m2(&self) -> f64 {
        std::f64::consts::PI * (self.outer_radius_m.powi(2) - self.inner_radius_m.powi(2))
    }
}

/// Rotor mast from the gearbox top to the hub centre: steel tube 160 mm OD, 15 mm wall.
pub(crate) const MAST: Tube =
    Tube { pid: 21, name: "rotor mast", outer_radius_m: 0.08, inner_radius_m: 0.065, material: STEEL };

/// PID of the strut PROD (steel); its area is set from the strut length for the stiffness below.
pub(crate) const STRUT_PID: u32 = 31;
/// Axial stiffness of each main-gearbox strut, EA/L (N/m).
pub(crate) const STRUT_AXIAL_STIFFNESS_N_PER_M: f64 = 2.5e7;
/// Torsion constant of the strut PROD (m^4); irrelevant for pinned struts but required by some readers.
pub(crate) const STRUT_TORSION_M4: f64 = 1.0e-8;

/// Anti-torque/base-plate springs (CELAS2) between each gearbox foot and its roof grid, in
/// $x$ and in $y$ (N/m). The feet are 1 m apart, so the yaw stiffness is
/// $2 k (0.5\,\mathrm{m})^2$.
pub(crate) const BASE_SHEAR_STIFFNESS_N_PER_M: f64 = 5.0e6;
