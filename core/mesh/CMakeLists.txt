# The polygon mesh: a halfedge mesh (OpenMesh, Debian libopenmesh-dev) for adjacency, one-rings, boundaries and
# edges; triangulation, face areas and area-weighted normals on flat arrays; CSR adjacency and geodesics on the
# neutral. OpenMesh is a private dependency: no header of this layer includes it.
find_package(OpenMesh REQUIRED CONFIG)
blendmap_folder_sources(sources core/mesh)
blendmap_layer(mesh FOLDER core/mesh DEPS util SOURCES ${sources} PRIVATE_LINKS OpenMeshCore)
