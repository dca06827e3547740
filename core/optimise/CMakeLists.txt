#Geometry optimiser(docs / engine.md) : rotor azimuths, arm lengths, cant, dihedral, height and
#omega_max chosen by NLopt(COBYLA, multi - start on a thread pool) for fault tolerance.A library of
#its own on the analysis layer, beside the layout search.
add_library(mavrisk_optimise STATIC geometry_optimiser.cpp optimise_json.cpp)
    target_include_directories(mavrisk_optimise PUBLIC "${PROJECT_SOURCE_DIR}")
        target_link_libraries(mavrisk_optimise PUBLIC mavrisk_analysis PRIVATE NLopt::nlopt)
