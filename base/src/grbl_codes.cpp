#include "basso/base/grbl_codes.h"

namespace basso::grbl {

std::string_view error_message(int n) {
  switch (n) {
    case 1:
      return "Expected command letter: G-code words consist of a letter and a value";
    case 2:
      return "Bad number format: missing the expected value or the number is not valid";
    case 3:
      return "Invalid statement: '$' system command not recognized or supported";
    case 4:
      return "Value < 0: negative value received for an expected positive value";
    case 5:
      return "Setting disabled: homing cycle is not enabled via settings";
    case 6:
      return "Value < 3 usec: minimum step pulse time must be greater than 3 usec";
    case 7:
      return "EEPROM read fail: using defaults";
    case 8:
      return "Not idle: '$' command cannot be used unless Grbl is IDLE";
    case 9:
      return "G-code lock: G-code commands are locked out during alarm or jog state";
    case 10:
      return "Homing not enabled: soft limits cannot be enabled without homing";
    case 11:
      return "Line overflow: max characters per line exceeded, line not executed";
    case 12:
      return "Step rate > 30kHz: setting value exceeds the maximum step rate";
    case 13:
      return "Check Door: safety door detected as opened";
    case 14:
      return "Line length exceeded: build info or startup line too long for EEPROM";
    case 15:
      return "Travel exceeded: jog target exceeds machine travel, jog ignored";
    case 16:
      return "Invalid jog command: no '=' or prohibited G-code";
    case 17:
      return "Setting disabled: laser mode requires PWM output";
    case 20:
      return "Unsupported command: unsupported or invalid G-code command in block";
    case 21:
      return "Modal group violation: more than one command from the same modal group";
    case 22:
      return "Undefined feed rate: feed rate has not yet been set";
    case 23:
      return "G-code command in block requires an integer value";
    case 24:
      return "More than one G-code command that requires axis words in block";
    case 25:
      return "Repeated G-code word found in block";
    case 26:
      return "No axis words found in block for a command that requires them";
    case 27:
      return "Line number value is invalid";
    case 28:
      return "G-code command is missing a required value word";
    case 29:
      return "G59.x work coordinate systems are not supported";
    case 30:
      return "G53 only allowed with G0 and G1 motion modes";
    case 31:
      return "Axis words found in block when no command uses them";
    case 32:
      return "G2 and G3 arcs require at least one in-plane axis word";
    case 33:
      return "Motion command target is invalid";
    case 34:
      return "Arc radius value is invalid";
    case 35:
      return "G2 and G3 arcs require at least one in-plane offset word";
    case 36:
      return "Unused value words found in block";
    case 37:
      return "G43.1 dynamic tool length offset is not assigned to the tool length axis";
    case 38:
      return "Tool number greater than max supported value";
    default:
      return "unknown error";
  }
}

std::string_view alarm_message(int n) {
  switch (n) {
    case 1:
      return "Hard limit triggered: position is likely lost, re-homing is recommended";
    case 2:
      return "Soft limit: motion target exceeds machine travel, position retained";
    case 3:
      return "Reset while in motion: position may be lost, re-homing is recommended";
    case 4:
      return "Probe fail: probe not in the expected initial state";
    case 5:
      return "Probe fail: probe did not contact the workpiece";
    case 6:
      return "Homing fail: reset during active homing cycle";
    case 7:
      return "Homing fail: safety door opened during homing";
    case 8:
      return "Homing fail: cycle failed to clear limit switch when pulling off";
    case 9:
      return "Homing fail: could not find limit switch within search distance";
    case 10:
      return "Homing fail: could not find the second limit switch for self-squaring";
    default:
      return "unknown alarm";
  }
}

}  // namespace basso::grbl
