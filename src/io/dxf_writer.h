#pragma once
/// @file
/// A DXF document writer (internal): AutoCAD 2000 (AC1015) ASCII DXF with the structure that
/// CAD programs and audits expect of that version: every object with a handle and its owner's
/// handle, the subclass markers, the nine symbol tables, block records for model space, paper
/// space and each block, and the OBJECTS section's root dictionary with the groups, layouts,
/// multiline styles, plot settings and plot style names dictionaries. Units are millimetres
/// ($INSUNITS = 4); the header's extents are those of the model space entities.
///
/// dxflib (the project's DXF reader) also writes DXF, but its R2000 output needs an audit's
/// fixes (owner handles of its dictionaries, an uninitialised handle in the dimension style);
/// this writer is the part of the format the layout needs, written to the reference.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <deque>
#include <string>
#include <utility>
#include <vector>

namespace holdfast::dxf {

/// A layer: its name and its AutoCAD colour index (1 red, 3 green, 5 blue, 6 magenta, 7
/// black on white and white on black, 8 grey, 30 orange).
struct Layer {
  std::string name;
  int colour = 7;
};

/// A block attribute: shown as text, read by CAD as data (the tag names the field).
struct Attribute {
  std::string tag;    ///< "NAME", "TYPE", "PART_NO": upper case, no spaces
  std::string value;  ///< the text
};

/// Entities to draw: in model space or in a block. Coordinates in mm, angles in degrees
/// counter-clockwise from +x.
class Entities {
 public:
  void Line(const std::string& layer, const Eigen::Vector2d& a, const Eigen::Vector2d& b);
  void Circle(const std::string& layer, const Eigen::Vector2d& centre, double radius);
  /// Counter-clockwise from `start_deg` to `end_deg`.
  void Arc(const std::string& layer, const Eigen::Vector2d& centre, double radius, double start_deg,
           double end_deg);
  /// A closed LWPOLYLINE; `bulges[i]` (tan of a quarter of the arc's signed sweep, 0 straight)
  /// is the edge from point i to point i + 1.
  void ClosedPolyline(const std::string& layer, const std::vector<Eigen::Vector2d>& points,
                      const std::vector<double>& bulges);
  /// TEXT of height `height` (mm) whose left baseline end is at `at`.
  void Text(const std::string& layer, const Eigen::Vector2d& at, double height,
            const std::string& text);
  /// An attribute definition in a block (the block's INSERTs give the values): invisible when
  /// `visible` is false.
  void AttributeDefinition(const std::string& layer, const Eigen::Vector2d& at, double height,
                           const std::string& tag, bool visible);
  /// A reference to block `block` with its base point at `at`, turned by `angle_deg`, with
  /// attribute values (one per attribute definition of the block, same tags).
  void Insert(const std::string& layer, const std::string& block, const Eigen::Vector2d& at,
              double angle_deg, const std::vector<Attribute>& attributes);

  /// Box of the entities' geometry (arcs by their extreme points, text by an estimate of its
  /// width of 0.8 x height per character); empty when there are none. INSERTs are not counted
  /// (their block's extents are added by the document).
  [[nodiscard]] Eigen::AlignedBox2d Extents() const { return box_; }

 private:
  friend class Document;
  struct Item {
    enum class Kind { kLine, kCircle, kArc, kPolyline, kText, kAttdef, kInsert } kind;
    std::string layer;
    std::vector<Eigen::Vector2d> points;
    std::vector<double> numbers;  // radius, angles, bulges, height
    std::string text;             // text, tag, block name
    std::vector<Attribute> attributes;
    bool visible = true;
  };
  std::vector<Item> items_;
  Eigen::AlignedBox2d box_;
};

/// A DXF document: layers, blocks (each with its own entities, base point at its origin) and
/// the model space. Layer "0" always exists. Names must be unique; entities must name a layer
/// of the document and INSERTs a block defined before Write.
class Document {
 public:
  explicit Document(std::vector<Layer> layers);
  /// The model space's entities.
  Entities& model() { return model_; }
  /// Defines block `name` (letters, digits, '_' and '-'); returns its entities.
  Entities& Block(const std::string& name);
  /// The document as DXF text (CRLF-free, "\n" line ends). Throws std::invalid_argument for an
  /// entity on an unknown layer or an INSERT of an unknown block.
  [[nodiscard]] std::string Write() const;

 private:
  std::vector<Layer> layers_;
  std::deque<std::pair<std::string, Entities>> blocks_;  // deque: Block's references stay valid
  Entities model_;
};

}  // namespace holdfast::dxf
