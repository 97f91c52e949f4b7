#include "penumbra/scene/diagnostic.hpp"

#include <sstream>

namespace penumbra {

std::string format(const Diagnostic& d) {
  std::ostringstream os;
  os << (d.loc.file.empty() ? "<input>" : d.loc.file);
  if (d.loc.line > 0) {
    os << ':' << d.loc.line;
    if (d.loc.column > 0) os << ':' << d.loc.column;
  }
  os << ": " << (d.severity == Severity::error ? "error" : "warning") << ": " << d.message << " [" << d.code << ']';
  return os.str();
}

namespace {
std::string first_message(const std::vector<Diagnostic>& ds) {
  for (const Diagnostic& d : ds)
    if (d.severity == Severity::error) return format(d);
  return ds.empty() ? std::string("bad input") : format(ds.front());
}
} // namespace

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(first_message(diagnostics)), m_diagnostics(std::move(diagnostics)) {}

InputError::InputError(FileLoc loc, std::string code, std::string message)
    : InputError(std::vector<Diagnostic>{Diagnostic{Severity::error, std::move(code), std::move(loc), std::move(message)}}) {}

} // namespace penumbra
