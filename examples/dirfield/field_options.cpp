// The dirfield program: the shared field options and pipeline (see field_options.h).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "field_options.h"

#include <algorithm>

#include <dirfield/estimate_normals.h>
#include <dirfield/initial_directions.h>

#include <fstream>
#include <sstream>

namespace cli {

std::vector<Option> field_options() {
  return {
      {"source", "X,Y,Z,R[,RX,RY,RZ]", "a source: center, radius, optional reference direction", true},
      {"sink", "X,Y,Z,R[,RX,RY,RZ]", "a sink: center, radius, optional reference direction", true},
      {"directions", "FILE", "constrained directions, lines 'INDEX DX DY DZ' ('... free': unconstrained)"},
      {"random-seed", "S", "seed for components with no initial direction (default 0)"},
      {"radius", "H", "the neighborhood radius h (default 4 average spacings)"},
      {"passes", "N", "relaxation passes (default 10; per level with --method multiresolution)"},
      {"method", "wavefront|multiresolution|smoothest",
       "the paper's wavefront then relaxation (default); multiresolution relaxation from the initial\n"
       "directions (fast on large clouds); or the exact smoothest field (the energy's optimum)"},
      {"normals", "estimate|input", "estimate normals, or use the input's (default: input if it has them)"},
      orientation_option(),
      {"symmetry", "1|2|4", "a vector field (1, default), a line field (2) or a cross field (4)"},
      {"guide", "none|curvature|harmonic",
       "follow principal curvature directions, or the gradient of the harmonic potential from the sources\n"
       "to the sinks (no singularity but theirs); default none"},
      {"guide-weight", "W", "how strongly relaxation follows the guide (default 1)"},
  };
}

namespace {

std::vector<double> numbers(const std::string& option, const std::string& text) {
  std::vector<double> out;
  std::stringstream words(text);
  for (std::string word; std::getline(words, word, ',');) out.push_back(parse_real(option, word, -1e300, 1e300));
  return out;
}

dirfield::Discontinuity parse_discontinuity(const std::string& option, dirfield::Discontinuity::Kind kind,
                                            const std::string& text) {
  const std::vector<double> v = numbers(option, text);
  if (v.size() != 4 && v.size() != 7)
    throw Usage_error(option + ": expected X,Y,Z,R or X,Y,Z,R,RX,RY,RZ, got '" + text + "'");
  if (!(v[3] > 0)) throw Usage_error(option + ": the radius must be positive, got '" + text + "'");
  const Point center(v[0], v[1], v[2]);
  dirfield::Discontinuity d = kind == dirfield::Discontinuity::Kind::source ? dirfield::Discontinuity::source(center, v[3])
                                                                          : dirfield::Discontinuity::sink(center, v[3]);
  if (v.size() == 7) {
    if (v[4] == 0 && v[5] == 0 && v[6] == 0) throw Usage_error(option + ": the reference direction is zero");
    d = d.with_reference(Vector(v[4], v[5], v[6]));
  }
  return d;
}

/// The value of a named choice (the first is the default): "--NAME: expected a, b or c, got 'x'" otherwise.
template <class T>
T choice(const Arguments& args, const std::string& name, const std::vector<std::pair<std::string, T>>& choices) {
  const std::string text = args.text(name, choices.front().first);
  std::string expected;
  for (std::size_t i = 0; i != choices.size(); ++i) {
    if (choices[i].first == text) return choices[i].second;
    expected += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i].first;
  }
  throw Usage_error("--" + name + ": expected " + expected + ", got '" + text + "'");
}

void read_directions(const std::string& file, std::size_t points, Field_setup& setup) {
  std::ifstream in(file);
  if (!in) throw dirfield::IO_error(file + ": cannot open (missing or unreadable)");
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    std::istringstream words(line);
    std::string first;
    if (!(words >> first) || first[0] == '#') continue;
    const std::string where = file + " line " + std::to_string(number);
    double dx, dy, dz;
    std::string flag, extra;
    std::size_t used = 0;
    long long index = -1;
    try {
      index = std::stoll(first, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != first.size() || !(words >> dx >> dy >> dz))
      throw dirfield::IO_error(where + ": expected 'INDEX DX DY DZ [free]'");
    words >> flag;
    if ((!flag.empty() && flag != "free") || (words >> extra))
      throw dirfield::IO_error(where + ": unexpected '" + (flag != "free" ? flag : extra) + "' (only 'free' may follow)");
    if (index < 0 || std::size_t(index) >= points)
      throw dirfield::IO_error(where + ": index " + first + " is not a point (the input has " +
                               std::to_string(points) + ")");
    if (!std::isfinite(dx) || !std::isfinite(dy) || !std::isfinite(dz) || (dx == 0 && dy == 0 && dz == 0))
      throw dirfield::IO_error(where + ": the direction must be finite and nonzero");
    setup.directions.emplace_back(std::size_t(index), Vector(dx, dy, dz));
    setup.free_direction.push_back(flag == "free");
  }
}

}  // namespace

Option orientation_option() {
  return {"orientation", "global|mst",
          "how estimated normals are oriented: all at once, outward on closed surfaces (default), or by\n"
          "CGAL's spanning tree from the highest point"};
}

dirfield::Normal_orientation normal_orientation(const Arguments& args) {
  using Orientation = dirfield::Normal_orientation;
  return choice<Orientation>(args, "orientation", {{"global", Orientation::global}, {"mst", Orientation::mst}});
}

Field_setup parse_field_options(const Arguments& args, std::size_t points, const std::string& prefix) {
  Field_setup setup;
  using Kind = dirfield::Discontinuity::Kind;
  for (const auto& [name, kind] : {std::pair(prefix + "source", Kind::source), std::pair(prefix + "sink", Kind::sink)})
    for (const std::string& text : args.all(name)) setup.discontinuities.push_back(parse_discontinuity("--" + name, kind, text));
  setup.random_seed = unsigned(args.integer("random-seed", 0, 0, 4294967295L));
  setup.radius = args.real("radius", 0, 1e-300, 1e300);
  setup.passes = args.integer("passes", 10, 0, 100000);
  const std::string normals = args.text("normals", "");
  if (!normals.empty() && normals != "estimate" && normals != "input")
    throw Usage_error("--normals: expected estimate or input, got '" + normals + "'");
  setup.estimate_normals = normals == "estimate";
  setup.orientation = normal_orientation(args);
  setup.symmetry = int(args.integer("symmetry", 1, 1, 4));
  if (setup.symmetry == 3) throw Usage_error("--symmetry: expected 1, 2 or 4, got 3");
  using Guide = Field_setup::Guide;
  setup.guide = choice<Guide>(args, "guide", {{"none", Guide::none}, {"curvature", Guide::curvature}, {"harmonic", Guide::harmonic}});
  using Method = dirfield::Field_method;
  setup.method = choice<Method>(args, "method", {{"wavefront", Method::wavefront_relaxation},
                                         {"multiresolution", Method::multiresolution},
                                         {"smoothest", Method::smoothest}});
  setup.guide_weight = args.real("guide-weight", dirfield::default_guide_weight, 0, 1e6);
  if (args.has("guide-weight") && setup.guide == Field_setup::Guide::none)
    throw Usage_error("--guide-weight needs --guide curvature or --guide harmonic");
  if (setup.guide == Field_setup::Guide::harmonic && args.has("directions"))
    throw Usage_error("--guide harmonic comes from the sources and sinks alone; it cannot take --directions");
  if (args.has("directions")) read_directions(args.text("directions"), points, setup);
  return setup;
}

namespace {

/// Counts and warns of what estimating the normals did.
void report_normals(const dirfield::Normal_estimation_result& result, std::size_t points, Report& report) {
  report.count("normals_estimated", double(result.estimated));
  report.count("normal_components_oriented_separately", double(result.components));
  report.count("normal_fallbacks", double(result.fallbacks));
  if (result.fallbacks > 0)
    warn(std::to_string(result.fallbacks) + " of " + std::to_string(points) +
         " points got the normal +z: their neighbors are equal or on a line, with no tangent plane to fit");
}

/// Counts and warns of the graph's radius, degree and parts.
void report_graph(const dirfield::Neighborhood_graph& graph, Report& report) {
  report.count("radius", graph.radius());
  report.count("mean_neighbors", graph.mean_degree());
  const std::size_t parts = graph.connected_components().count();
  report.count("graph_components", double(parts));
  if (parts > 1) {
    std::ostringstream message;
    message << "the neighborhood graph falls into " << parts << " parts at h = " << graph.radius()
            << "; each part is directed on its own (a larger --radius joins them)";
    warn(message.str());
  }
}

/// Counts and warns of what the steps after the graph did.
void report_steps(const dirfield::Direction_field_result& result, const Field_setup& setup, std::size_t points,
                  Report& report) {
  if (result.harmonic) {
    report.count("harmonic_open_umbrellas", double(result.harmonic->open_umbrellas));
    report.count("harmonic_residual", result.harmonic->residual);
  }
  report.count("random_seeds", double(result.initialization.random_seeds));
  report.count("directions_from_guide", double(result.initialization.from_guide));
  if (setup.method == dirfield::Field_method::wavefront_relaxation) {
    const dirfield::Propagation_result& wavefront = result.propagation;
    report.count("wavefront_deferrals", double(wavefront.deferrals));
    report.count("wavefront_fallbacks", double(wavefront.fallbacks));
    if (wavefront.fallbacks > 0 && !wavefront.cancelled) {  // cancelled: Ctrl-C, not the radius
      std::ostringstream message;
      message << wavefront.fallbacks << " of " << points << " points got a fallback direction: no weight from a "
              << "directed neighbor at h = " << result.graph.radius() << " (a larger --radius avoids it)";
      warn(message.str());
    }
    report.count("energy_after_wavefront", result.relaxation.energy.front());
    report.count("energy_after_relaxation", result.relaxation.energy.back());
  } else if (setup.method == dirfield::Field_method::multiresolution) {
    report.count("levels", double(result.relaxation.levels));
    report.count("energy_after_relaxation", result.relaxation.energy.back());
  } else {
    const dirfield::Smoothest_field_result& exact = *result.smoothest;
    report.count("solver_iterations", double(exact.iterations));
    report.count("solver_residual", exact.residual);
    report.count("energy_lower_bound", exact.lower_bound);
    report.count("energy", exact.energy);
    report.count("unconstrained_components", double(exact.unconstrained_components));
  }
}

}  // namespace

Field_run prepare_samples(Point_cloud& cloud, const Field_setup& setup, Report& report) {
  namespace params = dirfield::parameters;
  const auto np = params::point_map(cloud.point_map()).normal_map(cloud.normal_map());
  return about_input(cloud, [&] {
    report.stage("normals");
    if (setup.estimate_normals || !cloud.has_normals)
      report_normals(dirfield::estimate_normals(cloud.indices, np.normal_orientation(setup.orientation)),
                     cloud.points.size(), report);
    else
      dirfield::prepare_normals(cloud.indices, np);  // the input's; a zero or NaN one is an error
    report.stage("graph");
    Field_run run;
    run.graph = setup.radius > 0 ? dirfield::build_neighborhood_graph(cloud.indices, np.neighbor_radius(setup.radius))
                                 : dirfield::build_neighborhood_graph(cloud.indices, np);
    report_graph(run.graph, report);
    run.field = dirfield::make_direction_field(cloud.indices, run.graph, np.symmetry_order(setup.symmetry));
    return run;
  });
}

Field_run run_field(Point_cloud& cloud, const Field_setup& setup, Report& report) {
  namespace params = dirfield::parameters;
  std::vector<Vector> given(cloud.points.size(), Vector(0, 0, 0));
  std::vector<unsigned char> constrained(cloud.points.size(), 1);
  for (std::size_t i = 0; i != setup.directions.size(); ++i) {
    given[setup.directions[i].first] = setup.directions[i].second;
    constrained[setup.directions[i].first] = setup.free_direction[i] ? 0 : 1;
  }
  const dirfield::Guidance guidance = setup.guide == Field_setup::Guide::harmonic  ? dirfield::Guidance::harmonic
                                      : setup.guide == Field_setup::Guide::curvature ? dirfield::Guidance::curvature
                                                                                     : dirfield::Guidance::none;
  const bool estimate = setup.estimate_normals || !cloud.has_normals;
  // Each step's callback draws its progress bar and stops it after Ctrl-C (the next step then throws).
  const auto np = params::point_map(cloud.point_map())
                      .normal_map(cloud.normal_map())
                      .input_normals(estimate ? dirfield::Input_normals::estimate : dirfield::Input_normals::use)
                      .normal_orientation(setup.orientation)
                      .symmetry_order(setup.symmetry)
                      .discontinuities(setup.discontinuities)
                      .direction_map(CGAL::make_property_map(given))
                      .point_is_constrained_map(CGAL::make_property_map(constrained))
                      .random_seed(setup.random_seed)
                      .guidance(guidance)
                      .guide_weight(setup.guide_weight)
                      .field_method(setup.method)
                      .number_of_iterations(setup.passes)
                      .callback(report.progress())
                      .stage_callback([&](const std::string& step) { report.stage(step); });
  return about_input(cloud, [&] {
    dirfield::Direction_field_result result =
        setup.radius > 0 ? dirfield::compute_direction_field(cloud.indices, np.neighbor_radius(setup.radius))
                         : dirfield::compute_direction_field(cloud.indices, np);
    report_graph(result.graph, report);
    if (estimate) report_normals(result.normals, cloud.points.size(), report);
    report_steps(result, setup, cloud.points.size(), report);
    Field_run run;
    run.graph = std::move(result.graph);
    run.field = std::move(result.field);
    run.propagation = std::move(result.propagation);
    run.relaxation = std::move(result.relaxation);
    if (result.smoothest) run.relaxation.energy.assign(1, result.smoothest->energy);
    run.harmonic = std::move(result.harmonic);
    run.curvatures = std::move(result.curvatures);
    run.curvature_guide = std::move(result.curvature_guide);
    const dirfield::Guide* guide = run.harmonic ? &run.harmonic->guide : run.curvatures ? &run.curvature_guide : nullptr;
    if (guide) report.count("guide_discrepancy", dirfield::guide_discrepancy(run.field, *guide));
    report.stage("singularities");
    run.singularities = dirfield::find_singularities(run.graph, run.field);
    run.spurious = dirfield::count_spurious(run.singularities, setup.discontinuities, run.graph.radius());
    report.end_stage();
    report.count("singularities", double(run.singularities.size()));
    report.count("singularity_index_sum", dirfield::index_sum(run.singularities));
    report.count("singularities_not_at_discontinuities", double(run.spurious));
    return run;
  });
}

std::vector<Option> tracing_options(const std::string& integrator) {
  return {{"step", "E", "streamline step length (default h/4)"},
          {"integrator", "euler|rk4", "streamline integrator (default " + integrator + ")"},
          {"projection", "mls|jet", "projection onto the surface (default mls)"}};
}

Tracing_setup parse_tracing_options(const Arguments& args, const std::string& integrator) {
  Tracing_setup setup;
  const std::string name = args.text("integrator", integrator), projection = args.text("projection", "mls");
  if (name != "euler" && name != "rk4") throw Usage_error("--integrator: expected euler or rk4, got '" + name + "'");
  if (projection != "mls" && projection != "jet") throw Usage_error("--projection: expected mls or jet, got '" + projection + "'");
  setup.integrator = name == "rk4" ? dirfield::Integrator::rk4 : dirfield::Integrator::euler;
  setup.jet = projection == "jet";
  setup.step = args.real("step", 0, 1e-300, 1e300);
  return setup;
}

const std::vector<std::string>& field_shaping_options() {
  static const std::vector<std::string> names{"guide", "guide-weight", "method", "passes", "symmetry", "random-seed"};
  return names;
}

bool harmonic_method(const Arguments& args, const std::string& option, const std::string& other,
                     const std::vector<dirfield::Discontinuity>& ds, const std::vector<std::string>& shaping) {
  const bool one_each = ds.size() == 2 && ds[0].kind != ds[1].kind;
  const bool shaped = std::any_of(shaping.begin(), shaping.end(), [&](const std::string& o) { return args.has(o); });
  const std::string name = args.text(option, one_each && !shaped ? "harmonic" : other);
  if (name != "harmonic" && name != other)
    throw Usage_error("--" + option + ": expected harmonic or " + other + ", got '" + name + "'");
  if (name == other) return false;
  if (!one_each) throw Usage_error("--" + option + " harmonic needs exactly one source and one sink");
  for (const std::string& o : shaping)
    if (args.has(o))
      throw Usage_error("--" + o + " shapes a direction field or its streamlines, which --" + option +
                        " harmonic does not use (add --" + option + " " + other + ")");
  return true;
}

Field_columns field_columns(const Field_run& run) {
  const std::size_t n = run.graph.number_of_vertices();
  Field_columns c;
  c.direction.resize(n);
  c.dist.resize(n);
  c.constrained.resize(n);
  for (dirfield::Neighborhood_graph::Vertex v = 0; v != n; ++v) {
    const std::size_t i = run.graph.input_index(v);
    const auto& d = run.field.direction(v);
    c.direction[i] = Vector(d.x(), d.y(), d.z());
    c.dist[i] = float(run.propagation.dist[v]);
    c.constrained[i] = run.field.is_constrained(v) ? 1 : 0;
  }
  if (run.curvatures) {
    c.k1.resize(n);
    c.k2.resize(n);
    for (dirfield::Neighborhood_graph::Vertex v = 0; v != n; ++v) {
      c.k1[run.graph.input_index(v)] = float(run.curvatures->k1[v]);
      c.k2[run.graph.input_index(v)] = float(run.curvatures->k2[v]);
    }
  }
  if (run.harmonic) {
    c.potential.resize(n);
    for (dirfield::Neighborhood_graph::Vertex v = 0; v != n; ++v)
      c.potential[run.graph.input_index(v)] = float(run.harmonic->potential[v]);
  }
  return c;
}

}  // namespace cli
