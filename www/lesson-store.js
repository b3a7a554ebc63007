// A student's work on one lesson, kept in this browser only (localStorage, under
// `wheelrail.lesson.ID`) and never sent anywhere: the predictions (committed or not yet) and the
// answers to the check questions. "Start over" clears it.

const key = (id) => `wheelrail.lesson.${id}`;
const empty = () => ({ predictions: {}, committed: {}, answers: {} });

/** The saved work of lesson `id` (empty if none, or if the browser keeps no storage). */
export function loadWork(id) {
  try {
    const saved = JSON.parse(localStorage.getItem(key(id)) || 'null');
    return saved && typeof saved === 'object' ? { ...empty(), ...saved } : empty();
  } catch {
    return empty();
  }
}

export function saveWork(id, work) {
  try {
    localStorage.setItem(key(id), JSON.stringify(work));
  } catch {
    // storage full or refused (a private window): the lesson still works, it is just not kept
  }
}

export function clearWork(id) {
  try {
    localStorage.removeItem(key(id));
  } catch {
    // nothing kept, nothing to clear
  }
}
