#pragma once
// numpy broadcasting for the theory solvers: named inputs (scalars, lists, arrays of any
// shape) are broadcast to one shape by numpy's rules, and a per-point C++ function fills
// named output columns of that shape. The loop runs without the GIL and copies nothing:
// each input is read through its own (zero for broadcast axes) strides. Hand-written
// because pybind11::vectorize returns one value per point and the solvers return several.
#include <cstddef>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "gouge/support/error.hpp"

namespace gouge::python {

namespace py = pybind11;

// How an output column is handed to Python: float64, int64 or bool (stored as double).
enum class Kind { real, integer, boolean };
struct Output {
  std::string name;
  Kind kind = Kind::real;
};

class Broadcast {
 public:
  // `inputs`: (parameter name, Python value). Throws ConfigError naming a parameter that is
  // not numeric, and naming the two parameters whose shapes do not broadcast.
  explicit Broadcast(const std::vector<std::pair<std::string, py::object>>& inputs) {
    for (const auto& [name, value] : inputs) {
      if (value.is_none()) throw ConfigError(name, "expected a number or an array of numbers, got None");
      auto a = py::array_t<double, py::array::forcecast>::ensure(value);
      if (!a) {
        PyErr_Clear();
        throw ConfigError(name, fmt::format("expected a number or an array of numbers, got {}",
                                            std::string(py::str(py::type::of(value).attr("__name__")))));
      }
      names_.push_back(name);
      arrays_.push_back(std::move(a));
    }
    std::size_t ndim = 0;
    for (const auto& a : arrays_) ndim = std::max<std::size_t>(ndim, a.ndim());
    shape_.assign(ndim, 1);
    std::vector<std::string> owner(ndim);
    for (std::size_t j = 0; j < arrays_.size(); ++j) {
      const auto& a = arrays_[j];
      const std::size_t off = ndim - a.ndim();
      for (std::size_t d = 0; d < static_cast<std::size_t>(a.ndim()); ++d) {
        const auto n = static_cast<std::size_t>(a.shape(d));
        if (n == 1) continue;
        if (shape_[off + d] == 1) {
          shape_[off + d] = n;
          owner[off + d] = names_[j];
        } else if (shape_[off + d] != n) {
          throw ConfigError(names_[j], fmt::format("shape {} does not broadcast with the shape of {} (axis {}: {} vs {})",
                                                   shape_text(a), owner[off + d], off + d, n, shape_[off + d]));
        }
      }
    }
    size_ = 1;
    for (auto n : shape_) size_ *= n;
    // Element strides per result axis (0 where the input is broadcast).
    strides_.assign(arrays_.size(), std::vector<std::ptrdiff_t>(ndim, 0));
    for (std::size_t j = 0; j < arrays_.size(); ++j) {
      const auto& a = arrays_[j];
      const std::size_t off = ndim - a.ndim();
      for (std::size_t d = 0; d < static_cast<std::size_t>(a.ndim()); ++d)
        if (a.shape(d) != 1) strides_[j][off + d] = a.strides(d) / static_cast<std::ptrdiff_t>(sizeof(double));
      data_.push_back(a.data());
    }
  }

  std::size_t size() const { return size_; }

  // Calls f(in, out) at every point (row-major order): in[j] is input j's value there,
  // f writes outputs.size() values to out. A ConfigError or NumericalError thrown at a
  // point is rethrown with the point's index appended. Returns {name: array} (a numpy
  // scalar per name when every input was a scalar).
  template <class F>
  py::dict run(const std::vector<Output>& outputs, F&& f) const {
    const std::size_t n_out = outputs.size(), n_in = arrays_.size(), ndim = shape_.size();
    std::vector<py::array_t<double>> columns;
    std::vector<double*> out_ptr;
    std::vector<py::ssize_t> shape(shape_.begin(), shape_.end());
    for (std::size_t k = 0; k < n_out; ++k) {
      columns.emplace_back(shape);
      out_ptr.push_back(columns.back().mutable_data());
    }
    {
      py::gil_scoped_release nogil;
      std::vector<std::size_t> idx(ndim, 0);
      std::vector<std::ptrdiff_t> offset(n_in, 0);
      std::vector<double> in(n_in), out(n_out);
      for (std::size_t p = 0; p < size_; ++p) {
        for (std::size_t j = 0; j < n_in; ++j) in[j] = data_[j][offset[j]];
        try {
          f(in.data(), out.data());
        } catch (const ConfigError& e) {
          throw KeyedError(e.key(), fmt::format("{}{}", e.what(), where(idx)));
        } catch (const NumericalError& e) {
          throw NumericalError(fmt::format("{}{}", e.what(), where(idx)));
        }
        for (std::size_t k = 0; k < n_out; ++k) out_ptr[k][p] = out[k];
        // Odometer over the result shape, last axis fastest.
        for (std::size_t d = ndim; d-- > 0;) {
          if (++idx[d] < shape_[d]) {
            for (std::size_t j = 0; j < n_in; ++j) offset[j] += strides_[j][d];
            break;
          }
          idx[d] = 0;
          for (std::size_t j = 0; j < n_in; ++j) offset[j] -= strides_[j][d] * static_cast<std::ptrdiff_t>(shape_[d] - 1);
        }
      }
    }
    py::dict result;
    for (std::size_t k = 0; k < n_out; ++k) {
      py::object col = columns[k];
      if (outputs[k].kind == Kind::integer) col = col.attr("astype")("int64");
      if (outputs[k].kind == Kind::boolean) col = col.attr("astype")("bool");
      if (ndim == 0) col = col[py::tuple()];
      result[py::str(outputs[k].name)] = col;
    }
    return result;
  }

 private:
  static std::string shape_text(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) s += fmt::format("{}{}", d ? ", " : "", a.shape(d));
    return s + (a.ndim() == 1 ? ",)" : ")");
  }
  std::string where(const std::vector<std::size_t>& idx) const {
    if (idx.empty()) return "";
    std::string s = " (at index (";
    for (std::size_t d = 0; d < idx.size(); ++d) s += fmt::format("{}{}", d ? ", " : "", idx[d]);
    return s + (idx.size() == 1 ? ",) of the broadcast inputs)" : ") of the broadcast inputs)");
  }

  std::vector<std::string> names_;
  std::vector<py::array_t<double, py::array::forcecast>> arrays_;
  std::vector<const double*> data_;
  std::vector<std::size_t> shape_;
  std::vector<std::vector<std::ptrdiff_t>> strides_;
  std::size_t size_ = 1;
};

}  // namespace gouge::python
