# render: Embree ray tracing, OSMesa previews, video assembly.
