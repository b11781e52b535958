// dirfield's own named parameters, as an X-macro list (no include guard, like CGAL's own list).
// DIRFIELD_add_named_parameter(tag type, tag value, builder function name)
// Each name is checked against CGAL's list at compile time: a clash fails to build (see parameters.h).

// neighborhood graph
DIRFIELD_add_named_parameter(neighbor_count_t, neighbor_count, neighbor_count)
DIRFIELD_add_named_parameter(spacing_factor_t, spacing_factor, spacing_factor)
DIRFIELD_add_named_parameter(minimum_neighbors_t, minimum_neighbors, minimum_neighbors)
DIRFIELD_add_named_parameter(maximum_graph_bytes_t, maximum_graph_bytes, maximum_graph_bytes)
DIRFIELD_add_named_parameter(neighborhood_graph_t, neighborhood_graph, neighborhood_graph)

// normals
DIRFIELD_add_named_parameter(normal_estimator_t, normal_estimator, normal_estimator)
DIRFIELD_add_named_parameter(normal_neighbors_t, normal_neighbors, normal_neighbors)
DIRFIELD_add_named_parameter(input_normals_t, input_normals, input_normals)
DIRFIELD_add_named_parameter(normal_orientation_t, normal_orientation, normal_orientation)

// direction fields
DIRFIELD_add_named_parameter(symmetry_order_t, symmetry_order, symmetry_order)
DIRFIELD_add_named_parameter(discontinuities_t, discontinuities, discontinuities)
DIRFIELD_add_named_parameter(direction_map_t, direction_map, direction_map)
DIRFIELD_add_named_parameter(direction_estimator_t, direction_estimator, direction_estimator)
DIRFIELD_add_named_parameter(wavefront_order_t, wavefront_order, wavefront_order)
DIRFIELD_add_named_parameter(transport_directions_t, transport_directions, transport_directions)
DIRFIELD_add_named_parameter(normal_agreement_angle_t, normal_agreement_angle, normal_agreement_angle)
DIRFIELD_add_named_parameter(relaxation_order_t, relaxation_order, relaxation_order)
DIRFIELD_add_named_parameter(relaxation_radii_t, relaxation_radii, relaxation_radii)
DIRFIELD_add_named_parameter(energy_tolerance_t, energy_tolerance, energy_tolerance)
DIRFIELD_add_named_parameter(update_order_t, update_order, update_order)
DIRFIELD_add_named_parameter(multiresolution_t, multiresolution, multiresolution)
DIRFIELD_add_named_parameter(field_method_t, field_method, field_method)
DIRFIELD_add_named_parameter(coarsest_level_points_t, coarsest_level_points, coarsest_level_points)
DIRFIELD_add_named_parameter(solver_tolerance_t, solver_tolerance, solver_tolerance)
DIRFIELD_add_named_parameter(maximum_solver_iterations_t, maximum_solver_iterations, maximum_solver_iterations)

// guides
DIRFIELD_add_named_parameter(guide_t, guide, guide)
DIRFIELD_add_named_parameter(guide_weight_t, guide_weight, guide_weight)
DIRFIELD_add_named_parameter(harmonic_solver_t, harmonic_solver, harmonic_solver)
DIRFIELD_add_named_parameter(curvature_neighbors_t, curvature_neighbors, curvature_neighbors)
DIRFIELD_add_named_parameter(guidance_t, guidance, guidance)

// surfaces and streamlines
DIRFIELD_add_named_parameter(vanishing_fraction_t, vanishing_fraction, vanishing_fraction)
DIRFIELD_add_named_parameter(field_interpolation_t, field_interpolation, field_interpolation)
DIRFIELD_add_named_parameter(step_length_t, step_length, step_length)
DIRFIELD_add_named_parameter(integrator_t, integrator, integrator)
DIRFIELD_add_named_parameter(backward_t, backward, backward)
DIRFIELD_add_named_parameter(maximum_length_t, maximum_length, maximum_length)
DIRFIELD_add_named_parameter(polar_method_t, polar_method, polar_method)
DIRFIELD_add_named_parameter(reuse_tolerance_t, reuse_tolerance, reuse_tolerance)

// maps between surfaces
DIRFIELD_add_named_parameter(fan_spacing_t, fan_spacing, fan_spacing)
DIRFIELD_add_named_parameter(fan_angles_t, fan_angles, fan_angles)
DIRFIELD_add_named_parameter(maximum_fan_lines_t, maximum_fan_lines, maximum_fan_lines)
DIRFIELD_add_named_parameter(line_progress_t, line_progress, line_progress)

// texture synthesis
DIRFIELD_add_named_parameter(texture_neighborhood_t, texture_neighborhood, texture_neighborhood)
DIRFIELD_add_named_parameter(texel_spacing_t, texel_spacing, texel_spacing)
DIRFIELD_add_named_parameter(texture_direction_t, texture_direction, texture_direction)
DIRFIELD_add_named_parameter(texture_search_t, texture_search, texture_search)
DIRFIELD_add_named_parameter(refinement_passes_t, refinement_passes, refinement_passes)
DIRFIELD_add_named_parameter(coherence_candidates_t, coherence_candidates, coherence_candidates)
DIRFIELD_add_named_parameter(pca_candidates_t, pca_candidates, pca_candidates)
DIRFIELD_add_named_parameter(color_deviation_t, color_deviation, color_deviation)

// writing files
DIRFIELD_add_named_parameter(float_coordinates_t, float_coordinates, float_coordinates)
DIRFIELD_add_named_parameter(stage_callback_t, stage_callback, stage_callback)
