ns_add_layer(mesh DEPS needlesteer::core Gmsh::Gmsh)
