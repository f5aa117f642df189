# surface: particle frames -> OpenVDB level sets (per-particle radius), meshes.
