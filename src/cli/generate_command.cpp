#include "cli/generate_command.hpp"

#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "io/io.hpp"
#include "scenegen/generate.hpp"

namespace graspcell {

namespace {

struct GenerateRequest {
  GenerateOptions options;
  std::string kinds;  ///< comma-separated
  std::vector<double> scale;  ///< --scale MIN,MAX (empty: 1,1)
  std::filesystem::path out;
};

void run_generate(GenerateRequest request) {
  std::stringstream list(request.kinds);
  for (std::string kind; std::getline(list, kind, ',');) {
    if (!kind.empty()) request.options.kinds.push_back(kind);
  }
  if (!request.scale.empty()) {
    request.options.scale_min = request.scale[0];
    request.options.scale_max = request.scale[1];
  }
  if (request.out.empty()) throw InputError("", 0, "--out", "missing output file");
  const std::string yaml = generate_scene_yaml(request.options);  // throws before anything is written
  write_text(request.out, yaml);
  std::cout << "wrote " << request.out.string() << " (" << request.options.objects << " objects"
            << (request.options.pile ? ", pile" : "") << ")\n";
}

}  // namespace

void add_generate_command(CLI::App& app, std::function<void()>& run_command) {
  auto request = std::make_shared<GenerateRequest>();
  CLI::App* sub = app.add_subcommand(
      "generate", "Write a seeded random scene file: procedural objects (and meshes from --mesh-dir) placed apart "
                  "or dropped into a pile, some in plastic bags");
  sub->add_option("--seed", request->options.seed, "Seed: same options and seed, same file")->capture_default_str();
  sub->add_option("--objects", request->options.objects, "Number of objects, 1..200")->capture_default_str();
  sub->add_flag("--pile", request->options.pile, "Stack them above the platform centre to settle into one pile");
  sub->add_option("--bagged", request->options.bagged_fraction, "Share of objects wrapped in a bag, [0, 1]")
      ->capture_default_str();
  sub->add_option("--kinds", request->kinds,
                  "Comma-separated generator kinds to draw from (default: box, cylinder, shattered_cylinder, "
                  "blob, l_bracket, tube, bottle)");
  sub->add_option("--mesh-dir", request->options.mesh_dir,
                  "Also draw meshes (metres) from every assimp-readable file under DIR (collision_vhacd.obj "
                  "beside one is its decomposition)");
  sub->add_option("--mesh-names", request->options.mesh_names,
                  "With --mesh-dir: comma-separated names of the only meshes drawn (a mesh's own folder name, as "
                  "YCB's <Name>/textured_simple_reoriented.obj, or its file stem)")
      ->delimiter(',');
  sub->add_option("--mesh-fraction", request->options.mesh_fraction,
                  "With --mesh-dir: share of objects that are meshes, [0, 1]")
      ->capture_default_str();
  sub->add_flag("--projector", request->options.projector,
                "Light the scene with the active-stereo dot projector (projector: {}, docs/render.md)");
  sub->add_option("--focal-length", request->options.focal_length,
                  "The rig's focal length, px (640 x 480 images); the disparity range follows the rig")
      ->capture_default_str();
  sub->add_option("--baseline", request->options.baseline, "The rig's stereo baseline, m")->capture_default_str();
  sub->add_option("--scale", request->scale,
                  "MIN,MAX: procedural objects' lengths scaled by a factor drawn from [MIN, MAX], each in [0.2, 2] "
                  "(tiny parts below 1)")
      ->delimiter(',')
      ->expected(2);
  sub->add_option("--thin", request->options.thin_fraction,
                  "Share of procedural objects drawn thin (plates, discs, 1-2 mm walls), [0, 1]")
      ->capture_default_str();
  sub->add_option("--gripper", request->options.grippers,
                  "Gripper file written into the scene (repeatable; default: the three in grippers/)");
  sub->add_option("--out", request->out, "Scene file to write (atomically)")->required();
  sub->callback([request, &run_command] { run_command = [request] { run_generate(*request); }; });
}

}  // namespace graspcell
