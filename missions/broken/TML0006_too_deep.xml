<!-- expect: TML0006 "task" -->
<!-- Generated: a runaway template nested its task 130 levels deep. -->
<mission name="Runaway nesting">
<task name="Level 1">
<task name="Level 2">
<task name="Level 3">
<task name="Level 4">
<task name="Level 5">
<task name="Level 6">
<task name="Level 7">
<task name="Level 8">
<task name="Level 9">
<task name="Level 10">
<task name="Level 11">
<task name="Level 12">
<task name="Level 13">
<task name="Level 14">
<task name="Level 15">
<task name="Level 16">
<task name="Level 17">
<task name="Level 18">
<task name="Level 19">
<task name="Level 20">
<task name="Level 21">
<task name="Level 22">
<task name="Level 23">
<task name="Level 24">
<task name="Level 25">
<task name="Level 26">
<task name="Level 27">
<task name="Level 28">
<task name="Level 29">
<task name="Level 30">
<task name="Level 31">
<task name="Level 32">
<task name="Level 33">
<task name="Level 34">
<task name="Level 35">
<task name="Level 36">
<task name="Level 37">
<task name="Level 38">
<task name="Level 39">
<task name="Level 40">
<task name="Level 41">
<task name="Level 42">
<task name="Level 43">
<task name="Level 44">
<task name="Level 45">
<task name="Level 46">
<task name="Level 47">
<task name="Level 48">
<task name="Level 49">
<task name="Level 50">
<task name="Level 51">
<task name="Level 52">
<task name="Level 53">
<task name="Level 54">
<task name="Level 55">
<task name="Level 56">
<task name="Level 57">
<task name="Level 58">
<task name="Level 59">
<task name="Level 60">
<task name="Level 61">
<task name="Level 62">
<task name="Level 63">
<task name="Level 64">
<task name="Level 65">
<task name="Level 66">
<task name="Level 67">
<task name="Level 68">
<task name="Level 69">
<task name="Level 70">
<task name="Level 71">
<task name="Level 72">
<task name="Level 73">
<task name="Level 74">
<task name="Level 75">
<task name="Level 76">
<task name="Level 77">
<task name="Level 78">
<task name="Level 79">
<task name="Level 80">
<task name="Level 81">
<task name="Level 82">
<task name="Level 83">
<task name="Level 84">
<task name="Level 85">
<task name="Level 86">
<task name="Level 87">
<task name="Level 88">
<task name="Level 89">
<task name="Level 90">
<task name="Level 91">
<task name="Level 92">
<task name="Level 93">
<task name="Level 94">
<task name="Level 95">
<task name="Level 96">
<task name="Level 97">
<task name="Level 98">
<task name="Level 99">
<task name="Level 100">
<task name="Level 101">
<task name="Level 102">
<task name="Level 103">
<task name="Level 104">
<task name="Level 105">
<task name="Level 106">
<task name="Level 107">
<task name="Level 108">
<task name="Level 109">
<task name="Level 110">
<task name="Level 111">
<task name="Level 112">
<task name="Level 113">
<task name="Level 114">
<task name="Level 115">
<task name="Level 116">
<task name="Level 117">
<task name="Level 118">
<task name="Level 119">
<task name="Level 120">
<task name="Level 121">
<task name="Level 122">
<task name="Level 123">
<task name="Level 124">
<task name="Level 125">
<task name="Level 126">
<task name="Level 127">
<task name="Level 128">
<task name="Level 129">
<task name="Level 130">
<action name="LAND"/>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</task>
</mission>
