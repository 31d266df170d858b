// How the page writes every number: one helper, fixed decimals, a true minus sign (−).

export const MINUS = "−";

/** `value` with exactly `decimals` decimals and a true minus: "−0.43", "10.00", "0.00". */
export function fixed(value, decimals = 2) {
  const text = Math.abs(value).toFixed(decimals);
  // −0.001 rounds to "0.00": no sign on a number that shows as zero.
  const zero = Number(text) === 0;
  return value < 0 && !zero ? `${MINUS}${text}` : text;
}

/** A value or a Q-value: always two decimals ("−0.43", "8.00"). */
export function value(number) {
  return fixed(number, 2);
}

/** Like `value` but with "+" on a positive number: "+1.45", "−0.10", "0.00". */
export function signedValue(number) {
  const text = fixed(number, 2);
  return number > 0 && Number(text) !== 0 ? `+${text}` : text;
}

/**
 * A reward or a return: signed, a whole number as a whole number ("+10", "−1", "0"),
 * anything else with two decimals ("+0.50", "−2.25").
 */
export function reward(number) {
  const whole = Number.isInteger(Math.round(number * 100) / 100);
  const text = whole ? fixed(Math.round(number), 0) : fixed(number, 2);
  return number > 0 && Number(text.replace(MINUS, "-")) !== 0 ? `+${text}` : text;
}

/**
 * A share as a whole percentage: "67%"; never "0%" for something that happened nor "100%"
 * for something that did not always ("under 1%", "over 99%"), as the library writes it.
 */
export function percent(share) {
  if (share > 0 && share < 0.005) return "under 1%";
  if (share < 1 && 1 - share < 0.005) return "over 99%";
  return `${Math.round(share * 100)}%`;
}

/** A library sentence with its numbers set with a true minus: "moved right: -1" → "… −1". */
export function typeset(text) {
  return text.replace(/(^|[\s(:=×+])-(?=\d|\.\d)/g, `$1${MINUS}`);
}
