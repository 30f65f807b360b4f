// A user's implicit surface f(x, y, z) as a muparser expression (Debian's libmuparser).
#include "domains.hpp"

#include <muParser.h>

namespace delone::surface {
namespace {

// One parser and its three variables; muparser binds variables by address, so they live
// with the parser. Evaluation is sequential (the refinement runs on one thread).
struct Expression {
  mu::Parser parser;
  double x = 0, y = 0, z = 0;
  double operator()(const Vec3& p) {
    x = p[0], y = p[1], z = p[2];
    return parser.Eval();
  }
};

} // namespace

ImplicitFunction expression_implicit(const std::string& text, const Vec3& centre, double radius,
                                     const std::string& parameter) {
  auto e = std::make_shared<Expression>();
  try {
    e->parser.DefineVar("x", &e->x);
    e->parser.DefineVar("y", &e->y);
    e->parser.DefineVar("z", &e->z);
    e->parser.SetExpr(text);
    // Parse now (muparser parses lazily), so a bad expression is an argument error here and
    // not a failure in the middle of the refinement.
    (*e)(centre);
  } catch (const mu::Parser::exception_type& error) {
    throw PluginError(DELONE_ERROR_INVALID_ARGUMENT, "parameter '" + parameter + "' of 'surface.mesh': " +
                                                         error.GetMsg() + " in '" + text + "'");
  }
  ImplicitFunction f;
  f.f = [e](const Vec3& p) {
    try {
      return (*e)(p);
    } catch (const mu::Parser::exception_type&) {
      return std::nan(""); // counts as outside
    }
  };
  f.centre = centre;
  f.radius = radius;
  f.what = "expression '" + text + "'";
  return f;
}

} // namespace delone::surface
