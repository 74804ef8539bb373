#include "plots/continuous/figure.h"

#include <vector>

#include <nlohmann/json.hpp>

namespace plots {

namespace {

nlohmann::json points(const std::vector<ContinuousObservation>& observations, const std::string& what) {
  nlohmann::json array = nlohmann::json::array();
  for (std::size_t t = 0; t < observations.size(); ++t) {
    if (observations[t].size() != 2) {
      throw InputError("figure: " + what + " observation " + std::to_string(t) + " has " +
                       std::to_string(observations[t].size()) + " values; a path figure draws 2-D observations");
    }
    array.push_back({observations[t][0], observations[t][1]});
  }
  return array;
}

nlohmann::json shapes(const std::vector<SceneShape>& scene) {
  nlohmann::json array = nlohmann::json::array();
  for (const SceneShape& shape : scene) {
    nlohmann::json item;
    item["kind"] = shape.kind == SceneShape::Kind::circle ? "circle" : "polyline";
    item["label"] = shape.label;
    item["radius"] = shape.radius;
    item["points"] = nlohmann::json::array();
    for (const Eigen::Vector2d& point : shape.points) item["points"].push_back({point.x(), point.y()});
    array.push_back(std::move(item));
  }
  return array;
}

}  // namespace

std::string path_figure_json(const PathFigure& figure) {
  nlohmann::json document;
  document["title"] = figure.title;
  document["tolerance"] = figure.tolerance;
  document["sketch"] = figure.structure.sketch ? nlohmann::json(*figure.structure.sketch) : nlohmann::json();
  document["alignment"] = figure.structure.alignment ? nlohmann::json(*figure.structure.alignment) : nlohmann::json();
  document["demonstrated"] = points(figure.demonstrated, "demonstrated");
  document["learned_label"] = figure.learned_label;
  document["learned"] = points(figure.learned, "learned");
  document["scene_start"] = shapes(figure.scene_start);
  document["scene_end"] = shapes(figure.scene_end);
  return document.dump(1);
}

}  // namespace plots
