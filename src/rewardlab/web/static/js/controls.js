// The simulator's controls, one set for the page and the notebook's Simulator widget: the
// move pad, the read-out (current reward, total, moves), the message and the reward graph.

const MARKUP = `
  <div class="pad" role="group" aria-label="Move the robot">
    <button type="button" class="up" data-testid="move-up" data-move="up" aria-keyshortcuts="ArrowUp">↑ Up</button>
    <button type="button" class="left" data-testid="move-left" data-move="left" aria-keyshortcuts="ArrowLeft">← Left</button>
    <button type="button" class="right" data-testid="move-right" data-move="right" aria-keyshortcuts="ArrowRight">Right →</button>
    <button type="button" class="down" data-testid="move-down" data-move="down" aria-keyshortcuts="ArrowDown">↓ Down</button>
    <button type="button" class="reset" data-testid="reset">↺ Reset</button>
  </div>
  <dl class="readout" data-testid="readout">
    <div><dt>Current reward</dt><dd data-testid="current-reward">0</dd></div>
    <div><dt>Total reward</dt><dd data-testid="total-reward">0</dd></div>
    <div><dt>Moves</dt><dd data-testid="move-count">0</dd></div>
  </dl>
  <p class="message-box"><span class="label">Message:</span>
    <span data-testid="message" aria-live="polite">Start moving the robot.</span></p>
  <figure class="graph-figure">
    <figcaption>Reward after each move <span class="muted">(up: reward, down: penalty)</span></figcaption>
    <div class="graph" data-testid="reward-graph" role="list" aria-label="Reward after each action"></div>
  </figure>`;

/** Put the controls into `box` (their parts carry data-testid: move-up, total-reward, …). */
export function mountControls(box) {
  box.innerHTML = MARKUP;
}
