#include "io/vtk_field_arrays.hpp"

#include <vtkDataSetAttributes.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkStringArray.h>

#include <set>
#include <string>

#include "io/output_error.hpp"

namespace runout::io::detail {
namespace {

int expected_components(FieldKind kind) {
  switch (kind) {
    case FieldKind::scalar: return 1;
    case FieldKind::vector_xz: return 2;
    case FieldKind::plane_strain_tensor: return 4;
    case FieldKind::components: return 0;  // any positive count
  }
  return 0;
}

void check_field(const PointField& field, std::size_t n_tuples, const std::filesystem::path& target) {
  const int expected = expected_components(field.kind);
  if (field.n_components < 1 || (expected != 0 && field.n_components != expected)) {
    throw OutputError(target, "field '" + field.name + "' has " + std::to_string(field.n_components) +
                                  " components, its kind needs " +
                                  (expected == 0 ? std::string("at least 1") : std::to_string(expected)));
  }
  const std::size_t needed = n_tuples * static_cast<std::size_t>(field.n_components);
  if (field.values.size() != needed) {
    throw OutputError(target, "field '" + field.name + "' has " + std::to_string(field.values.size()) +
                                  " values, expected " + std::to_string(needed) + " (" + std::to_string(n_tuples) +
                                  " points x " + std::to_string(field.n_components) + ")");
  }
}

vtkNew<vtkDoubleArray> to_vtk_array(const PointField& field, std::size_t n_tuples) {
  vtkNew<vtkDoubleArray> array;
  array->SetName(field.name.c_str());
  const auto n = static_cast<vtkIdType>(n_tuples);
  const double* in = field.values.data();
  switch (field.kind) {
    case FieldKind::vector_xz:
      array->SetNumberOfComponents(3);
      array->SetNumberOfTuples(n);
      for (vtkIdType i = 0; i < n; ++i) {
        const double tuple[3] = {in[2 * i], 0.0, in[2 * i + 1]};
        array->SetTypedTuple(i, tuple);
      }
      break;
    case FieldKind::plane_strain_tensor:
      // Ours (xx, zz, xz, yy) -> VTK's (XX, YY, ZZ, XY, YZ, XZ), see FieldKind.
      array->SetNumberOfComponents(6);
      array->SetNumberOfTuples(n);
      for (vtkIdType i = 0; i < n; ++i) {
        const double* s = in + 4 * i;
        const double tuple[6] = {s[0], s[3], s[1], 0.0, 0.0, s[2]};
        array->SetTypedTuple(i, tuple);
      }
      break;
    case FieldKind::scalar:
    case FieldKind::components:
      array->SetNumberOfComponents(field.n_components);
      array->SetNumberOfTuples(n);
      std::copy(field.values.begin(), field.values.end(), array->GetPointer(0));
      break;
  }
  return array;
}

}  // namespace

void add_fields(vtkDataSetAttributes& attributes, std::size_t n_tuples, const std::vector<PointField>& fields,
                const std::vector<IntegerField>& integer_fields, const std::filesystem::path& target) {
  std::set<std::string> names;
  const auto claim_name = [&](const std::string& name) {
    if (name.empty()) {
      throw OutputError(target, "a field has no name");
    }
    if (!names.insert(name).second) {
      throw OutputError(target, "two fields are named '" + name + "'");
    }
  };
  for (const auto& field : fields) {
    claim_name(field.name);
    check_field(field, n_tuples, target);
  }
  for (const auto& field : integer_fields) {
    claim_name(field.name);
    if (field.values.size() != n_tuples) {
      throw OutputError(target, "integer field '" + field.name + "' has " + std::to_string(field.values.size()) +
                                    " values, expected " + std::to_string(n_tuples));
    }
  }
  for (const auto& field : fields) {
    attributes.AddArray(to_vtk_array(field, n_tuples));
  }
  for (const auto& field : integer_fields) {
    vtkNew<vtkIntArray> array;
    array->SetName(field.name.c_str());
    array->SetNumberOfComponents(1);
    array->SetNumberOfTuples(static_cast<vtkIdType>(n_tuples));
    std::copy(field.values.begin(), field.values.end(), array->GetPointer(0));
    attributes.AddArray(array);
  }
}

void add_provenance(vtkFieldData& field_data, const Provenance& provenance) {
  for (const auto& [key, value] : provenance) {
    vtkNew<vtkStringArray> array;
    array->SetName(key.c_str());
    array->InsertNextValue(value);
    field_data.AddArray(array);
  }
}

}  // namespace runout::io::detail
