#pragma once
// Internal to io: turns the plain fields of point_field.hpp into VTK arrays, with the component
// mapping FieldKind documents, after checking that every field has one tuple a point.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "io/point_field.hpp"

class vtkDataSetAttributes;
class vtkFieldData;

namespace runout::io::detail {

// Adds the fields to attributes (the point data of a poly data or of an image), in order, as
// named arrays (none is made "active": ParaView lists them all and lets the user pick). Throws
// OutputError naming target and the field when a name is empty or repeated, or when a field's
// size or component count does not fit its kind.
void add_fields(vtkDataSetAttributes& attributes, std::size_t n_tuples, const std::vector<PointField>& fields,
                const std::vector<IntegerField>& integer_fields, const std::filesystem::path& target);

// One single-value string array a key.
void add_provenance(vtkFieldData& field_data, const Provenance& provenance);

}  // namespace runout::io::detail
