/**
 * @file conversions.h
 * @brief The one place where ROS messages and protocol types meet (REP-103 notes inline).
 */
#pragma once

#include <can_msgs/ModemData.h>
#include <can_msgs/OwttRange.h>
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <sensor_msgs/NavSatFix.h>

#include <string>

#include "marine_io/line_link.h"
#include "micromodem_driver/protocol/modem_engine.h"
#include "micromodem_driver/protocol/tdma.h"

namespace micromodem_driver {

/// OwttResult to message. Modem broadcast id 0 becomes the message's broadcast 255.
/// @param frame_id frame of the receiving modem's transducer
can_msgs::OwttRange toMsg(const protocol::OwttResult& r, const std::string& frame_id);

/// True when every floating-point field of @p m is finite (we never publish NaN).
bool allFinite(const can_msgs::OwttRange& m);

/**
 * @brief NavSatFix to the ship fix the CAN packet carries.
 * @param receive_s host UTC (s), used as the stamp when the message stamp is zero
 * @return fix flagged invalid for STATUS_NO_FIX or non-finite lat/lon
 */
protocol::ShipFix fromNavSatFix(const sensor_msgs::NavSatFix& f, double receive_s);

/// A received uplink frame to its message, stamped with the host receive time.
/// @param frame_id frame of the receiving modem's transducer
can_msgs::ModemData toMsg(const protocol::UplinkFrame& f, const std::string& frame_id);

/**
 * @brief A status payload to send. Its stamp is the message's, or @p receive_s (host UTC, s)
 * when the message stamp is zero; the slot refuses the payload once that is too old.
 */
protocol::UplinkPayload fromModemData(const can_msgs::ModemData& m, double receive_s);

/// Everything the diagnostics need, gathered under the driver's lock.
struct DiagInput {
  std::string name;
  bool vehicle = true;
  protocol::EngineStats engine;
  marine_io::LinkStats link;
  protocol::SchedulerStats tdma;
  double now_s = 0.0;           ///< host UTC (s)
  double toa_age_warn_s = 120;  ///< vehicle: warn when the last TOA is older (s)
  double sound_speed_mps = 0.0;
};

/// Diagnostic status: ERROR when the link is down, WARN on a stale TOA, else OK; all counters.
diagnostic_msgs::DiagnosticStatus toDiagnostic(const DiagInput& in);

}  // namespace micromodem_driver
