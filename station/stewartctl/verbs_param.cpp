// The parameter verbs: list, get, set, save, reset, backup, restore.
#include "stewartctl/ctl.hpp"

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "link/param_client.hpp"

namespace stewart::ctl {

namespace {

int with_table(const Options& o, Connection& c, std::vector<station::ParamRow>& rows) {
  int rc = c.open();
  if (rc < 0) rc = c.attach(false);
  if (rc >= 0) return rc;
  std::string error;
  if (!station::read_param_table(c.session(), c.timeout_ms(), rows, error)) {
    std::fprintf(stderr, "stewartctl: %s\n", error.c_str());
    return kExitFailed;
  }
  (void)o;
  return -1;
}

const station::ParamRow& need_row(const std::vector<station::ParamRow>& rows, const std::string& name) {
  const station::ParamRow* r = station::find_row(rows, name);
  if (r == nullptr) throw UsageError{"the platform has no parameter '" + name + "' (stewartctl param list)"};
  return *r;
}

void print_row(const station::ParamRow& r) {
  std::printf("%4u  %-32s %14.6g %-8s [%g .. %g] default %g%s  (%s)\n", r.id, r.name.c_str(), r.value, r.unit.c_str(),
              r.min, r.max, r.default_value, r.modified ? "  MODIFIED" : "", station::modes_text(r.modes).c_str());
}

}  // namespace

int verb_param_list(const Options& o, bool modified_only) {
  Connection c(o);
  std::vector<station::ParamRow> rows;
  const int rc = with_table(o, c, rows);
  if (rc >= 0) return rc;
  json a = json::array();
  for (const station::ParamRow& r : rows) {
    if (modified_only && !r.modified) continue;
    if (o.json) {
      a.push_back(station::row_json(r));
    } else {
      print_row(r);
    }
  }
  if (o.json) print_json({{"verb", "param list"}, {"result", "ack"}, {"params", a}});
  return kExitOk;
}

int verb_param_get(const Options& o, const std::string& name) {
  Connection c(o);
  std::vector<station::ParamRow> rows;
  const int rc = with_table(o, c, rows);
  if (rc >= 0) return rc;
  const station::ParamRow& r = need_row(rows, name);
  if (o.json) {
    json j = station::row_json(r);
    j["verb"] = "param get";
    j["result"] = "ack";
    print_json(j);
  } else {
    print_row(r);
  }
  return kExitOk;
}

int verb_param_set(const Options& o, const std::string& name, const std::string& value_text) {
  double value = 0;
  try {
    std::size_t used = 0;
    value = std::stod(value_text, &used);
    if (used != value_text.size() || !std::isfinite(value)) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw UsageError{"param set: '" + value_text + "' is not a number"};
  }
  Connection c(o);
  std::vector<station::ParamRow> rows;
  const int rc = with_table(o, c, rows);
  if (rc >= 0) return rc;
  const station::ParamRow& r = need_row(rows, name);
  protocol::Command s = protocol::make_command(MsgType::param_set);
  s.param_id = r.id;
  s.param_value = value;
  const Outcome a = c.session().request(s, c.timeout_ms());
  json extra{{"name", r.name}, {"id", r.id}};
  if (!a.values.empty()) extra["value"] = a.values.back().value;
  if (a.kind == Outcome::Kind::nack && a.reason == protocol::NackReason::out_of_range && !o.json) {
    std::fprintf(stderr, "%s takes %g .. %g %s\n", r.name.c_str(), r.min, r.max, r.unit.c_str());
  }
  const int status = report(o, "param set", a, extra);
  if (a.acked() && !o.json)
    std::printf("%s = %g %s (not saved: stewartctl param save)\n", r.name.c_str(),
                a.values.empty() ? value : a.values.back().value, r.unit.c_str());
  return status;
}

int verb_param_reset(const Options& o, const std::string& name, bool all) {
  if (all == !name.empty()) throw UsageError{"param reset wants one NAME, or --all"};
  Connection c(o);
  std::vector<station::ParamRow> rows;
  const int rc = with_table(o, c, rows);
  if (rc >= 0) return rc;
  protocol::Command s = protocol::make_command(MsgType::param_reset);
  s.param_id = all ? 0xFFFF : need_row(rows, name).id;
  return report(o, "param reset", c.session().request(s, c.timeout_ms()));
}

int verb_param_backup(const Options& o, const std::string& file) {
  Connection c(o);
  std::vector<station::ParamRow> rows;
  const int rc = with_table(o, c, rows);
  if (rc >= 0) return rc;
  const json b = station::backup_json(rows);
  std::ofstream out(file);
  out << b.dump(2) << "\n";
  out.close();
  if (!out) {
    std::fprintf(stderr, "stewartctl: cannot write %s\n", file.c_str());
    return kExitFailed;
  }
  if (o.json) {
    print_json({{"verb", "param backup"}, {"result", "ack"}, {"file", file}, {"params", b["params"].size()}});
  } else {
    std::printf("param backup: %zu parameters in %s\n", b["params"].size(), file.c_str());
  }
  return kExitOk;
}

int verb_param_restore(const Options& o, const std::string& file, bool save) {
  json backup;
  {
    std::ifstream in(file);
    if (!in) throw UsageError{"cannot read " + file};
    try {
      backup = json::parse(in);
    } catch (const json::parse_error& e) {
      throw UsageError{file + " is not JSON: " + e.what()};
    }
  }
  Connection c(o);
  std::vector<station::ParamRow> rows;
  const int rc = with_table(o, c, rows);
  if (rc >= 0) return rc;
  std::vector<station::RestoreStep> steps;
  std::vector<std::string> problems;
  if (!station::plan_restore(backup, rows, steps, problems)) {
    for (const std::string& p : problems) std::fprintf(stderr, "param restore: %s: %s\n", file.c_str(), p.c_str());
    std::fprintf(stderr, "param restore: nothing was sent\n");
    if (o.json) print_json({{"verb", "param restore"}, {"result", "refused"}, {"problems", problems}});
    return kExitFailed;
  }
  int failed = 0;
  for (const station::RestoreResult& r : station::send_restore(c.session(), steps, c.timeout_ms())) {
    if (!r.outcome.acked()) {
      ++failed;
      std::fprintf(stderr, "param restore: %s = %g: %s\n", r.row->name.c_str(), r.value,
                   station::describe(r.outcome).c_str());
    } else if (!o.json) {
      std::printf("%s = %g %s\n", r.row->name.c_str(), r.value, r.row->unit.c_str());
    }
  }
  Outcome saved;
  saved.kind = Outcome::Kind::ack;
  if (failed == 0 && save && !steps.empty()) {
    saved = c.session().request(protocol::make_command(MsgType::param_save), c.timeout_ms() * 3);
  }
  if (o.json) {
    print_json({{"verb", "param restore"},
                {"result", failed == 0 && saved.acked() ? "ack" : "nack"},
                {"changed", steps.size() - static_cast<std::size_t>(failed)},
                {"failed", failed},
                {"saved", save && saved.acked() && failed == 0}});
  } else {
    std::printf(
        "param restore: %zu changed, %d refused%s\n", steps.size() - static_cast<std::size_t>(failed), failed,
        failed == 0 && save ? (saved.acked() ? ", saved" : (", save: " + station::describe(saved)).c_str()) : "");
  }
  return failed == 0 && saved.acked() ? kExitOk : kExitFailed;
}

}  // namespace stewart::ctl
